// dqmotion io: format detection. Rules: formats.hpp.
#include "dqm/io/formats.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "dqm/io/error.hpp"
#include "dqm/io/seed_txt.hpp"
#include "dqm/io/session.hpp"
#include "dqm/io/text.hpp"
#include "dqm/io/trc.hpp"

namespace dqm::io {

namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// First line that is neither blank nor a `#` comment.
std::string firstDataLine(const std::string& head) {
  std::size_t a = 0;
  while (a < head.size()) {
    std::size_t b = head.find('\n', a);
    if (b == std::string::npos) b = head.size();
    const std::string_view l = trim(std::string_view(head).substr(a, b - a));
    if (!l.empty() && l.front() != '#') return std::string(l);
    a = b + 1;
  }
  return {};
}

bool startsWith(const std::string& s, std::size_t at, std::string_view what) {
  return s.size() >= at + what.size() && s.compare(at, what.size(), what) == 0;
}

}  // namespace

std::string toString(FileFormat f) {
  switch (f) {
    case FileFormat::kPoseCsv: return "pose CSV";
    case FileFormat::kPaperTable: return "paper table";
    case FileFormat::kLandmarksJsonl: return "landmark JSONL";
    case FileFormat::kSessionJson: return "session JSON";
    case FileFormat::kSeedTxt: return "seed .txt";
    case FileFormat::kTrc: return "OpenSim TRC";
    case FileFormat::kVideo: return "video";
    case FileFormat::kImage: return "image";
    case FileFormat::kMot: return "OpenSim .mot";
    case FileFormat::kBvh: return "BVH";
    case FileFormat::kGltf: return "glTF 2.0";
    case FileFormat::kUnknown: break;
  }
  return "unknown";
}

bool hasPoseColumnSet(const std::string& headerLine) {
  std::set<std::string> cols;
  for (auto c : split(headerLine, ',')) cols.insert(std::string(trim(c)));
  auto all = [&](std::initializer_list<const char*> names) {
    return std::all_of(names.begin(), names.end(), [&](const char* n) { return cols.count(n) > 0; });
  };
  return all({"q1", "q2", "q3", "q4", "q0_1", "q0_2", "q0_3", "q0_4"}) ||
         all({"qx", "qy", "qz", "qw", "x", "y", "z"}) || all({"rx", "ry", "rz", "x", "y", "z"}) ||
         all({"m00", "m01", "m02", "m03", "m10", "m11", "m12", "m13", "m20", "m21", "m22", "m23"});
}

FileFormat detectFormat(const std::string& head) {
  // binary media first (magic bytes)
  if (startsWith(head, 0, "\x89PNG\r\n\x1a\n")) return FileFormat::kImage;
  if (startsWith(head, 0, "\xff\xd8\xff")) return FileFormat::kImage;
  if (startsWith(head, 4, "ftyp")) return FileFormat::kVideo;
  if (startsWith(head, 0, "RIFF") && startsWith(head, 8, "AVI ")) return FileFormat::kVideo;
  if (startsWith(head, 0, "\x1a\x45\xdf\xa3")) return FileFormat::kVideo;
  if (startsWith(head, 0, "glTF")) return FileFormat::kGltf;  // glTF 2.0 §4.4.3: the .glb magic
  if (looksLikeTrc(head)) return FileFormat::kTrc;
  if (looksLikeSession(head)) return FileFormat::kSessionJson;
  const std::string_view t = trim(head);
  if (!t.empty() && t.front() == '{') {
    const std::string first(t.substr(0, t.find('\n')));
    const auto j = nlohmann::json::parse(first, nullptr, /*allow_exceptions=*/false);
    if (j.is_object() && j.contains("t") && j.contains("frame") &&
        (j.contains("pose") || j.contains("left_hand") || j.contains("right_hand")))
      return FileFormat::kLandmarksJsonl;
    return FileFormat::kUnknown;
  }
  if (looksLikeSeedTxt(std::string(t))) return FileFormat::kSeedTxt;
  const std::string header = firstDataLine(head);
  if (header.rfind("label,q0,q1,q2,q3,q00,q10,q20,q30", 0) == 0) return FileFormat::kPaperTable;
  if (hasPoseColumnSet(header)) return FileFormat::kPoseCsv;
  if (trim(header) == kPointsCsvHeader) return FileFormat::kPoseCsv;  // `capture --points`
  return FileFormat::kUnknown;
}

FileFormat detectInputFormat(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ParseError(path.string(), 0, "", "cannot open file");
  std::string head(64 * 1024, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.gcount()));
  return detectFormat(head);
}

FileFormat outputFormatFromExtension(const std::filesystem::path& path) {
  const std::string e = lower(path.extension().string());
  if (e == ".csv") return FileFormat::kPoseCsv;
  if (e == ".json") return FileFormat::kSessionJson;
  if (e == ".jsonl") return FileFormat::kLandmarksJsonl;
  if (e == ".txt") return FileFormat::kSeedTxt;
  if (e == ".trc") return FileFormat::kTrc;
  if (e == ".mot" || e == ".sto") return FileFormat::kMot;
  if (e == ".bvh") return FileFormat::kBvh;
  if (e == ".glb" || e == ".gltf") return FileFormat::kGltf;
  if (e == ".mp4" || e == ".avi" || e == ".mov" || e == ".mkv" || e == ".webm") return FileFormat::kVideo;
  if (e == ".png" || e == ".jpg" || e == ".jpeg") return FileFormat::kImage;
  return FileFormat::kUnknown;
}

}  // namespace dqm::io
