// The camera calibration file, YAML or JSON (calibration_file.hpp).
#include "dqm/io/calibration_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "dqm/io/atomic_file.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/text.hpp"

namespace dqm::io {
namespace {

constexpr int kVersion = 1;

// One value of the flat record, from either spelling.
struct Field {
  enum Kind { kScalar, kString, kList, kOther } kind = kScalar;
  std::size_t line = 0;            // 1-based in YAML; 0 (the whole file) in JSON
  std::string text;                // kScalar, kString; kOther: its JSON
  std::vector<std::string> items;  // kList: each a scalar's text
};
using Fields = std::map<std::string, Field>;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// ---- YAML subset --------------------------------------------------------------------------

// The line without a comment: '#' at its start or after whitespace, outside quotes (YAML 1.2
// §6.6: a comment is "#" preceded by white space).
std::string_view stripComment(std::string_view line) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
      return line.substr(0, i);
    }
  }
  return line;
}

bool isKeyChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

Fields parseYaml(std::string_view text, const std::string& file) {
  Fields fields;
  std::size_t lineNo = 0;
  for (std::string_view raw : split(text, '\n')) {
    ++lineNo;
    const std::string_view body = stripComment(raw);
    const std::string_view line = trim(body);
    if (line.empty()) continue;
    if (line == "---" || line == "..." || line.starts_with("%YAML")) continue;
    if (body.front() == ' ' || body.front() == '\t' || line.starts_with("- "))
      throw ParseError(
          file, lineNo, "",
          "nested YAML is not part of the calibration format (one 'key: value' a line)");
    const auto colon = line.find(':');
    if (colon == std::string_view::npos)
      throw ParseError(file, lineNo, "", "expected 'key: value', found '" + excerpt(line) + "'");
    const std::string key(trim(line.substr(0, colon)));
    if (key.empty() || !std::all_of(key.begin(), key.end(), isKeyChar))
      throw ParseError(file, lineNo, "", "expected 'key: value', found '" + excerpt(line) + "'");
    const std::string_view value = trim(line.substr(colon + 1));
    if (value.empty())
      throw ParseError(file, lineNo, key, "no value (nested YAML is not supported)");
    Field f;
    f.line = lineNo;
    if (value.front() == '[') {
      if (value.back() != ']')
        throw ParseError(file, lineNo, key, "a list must end with ']' on its line");
      f.kind = Field::kList;
      const std::string_view inner = trim(value.substr(1, value.size() - 2));
      if (!inner.empty())
        for (std::string_view item : split(inner, ',')) f.items.emplace_back(trim(item));
    } else if (value.front() == '"' || value.front() == '\'') {
      if (value.size() < 2 || value.back() != value.front())
        throw ParseError(file, lineNo, key, "unterminated quoted string");
      f.kind = Field::kString;
      f.text = std::string(value.substr(1, value.size() - 2));
    } else if (value.front() == '{' || value.front() == '&' || value.front() == '*' ||
               value.front() == '!' || value.front() == '|' || value.front() == '>') {
      throw ParseError(file, lineNo, key,
                       "'" + excerpt(value) + "' is not part of the calibration format");
    } else {
      f.text = std::string(value);
    }
    if (!fields.emplace(key, std::move(f)).second)
      throw ParseError(file, lineNo, key, "given twice");
  }
  return fields;
}

// ---- JSON ---------------------------------------------------------------------------------

std::string jsonScalarText(const nlohmann::json& v, const std::string& file,
                           const std::string& key) {
  if (v.is_number()) return v.dump();
  throw ParseError(file, 0, key, "expected a number, found " + excerpt(v.dump()));
}

Fields parseJson(std::string_view text, const std::string& file) {
  const auto j =
      nlohmann::json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw ParseError(file, 0, "", "not valid JSON");
  if (!j.is_object()) throw ParseError(file, 0, "", "expected a JSON object with the calibration");
  Fields fields;
  for (const auto& [key, v] : j.items()) {
    Field f;
    if (v.is_array()) {
      f.kind = Field::kList;
      for (const auto& item : v) f.items.push_back(jsonScalarText(item, file, key));
    } else if (v.is_string()) {
      f.kind = Field::kString;
      f.text = v.get<std::string>();
    } else if (v.is_number()) {
      f.text = v.dump();
    } else {
      f.kind = Field::kOther;  // a bool, null or object: an error if the key is one we read
      f.text = v.dump();
    }
    fields.emplace(key, std::move(f));  // nlohmann keeps the last of duplicate keys
  }
  return fields;
}

// ---- the record ---------------------------------------------------------------------------

class Reader {
 public:
  Reader(Fields fields, std::string file) : fields_(std::move(fields)), file_(std::move(file)) {}

  const Field* find(const std::string& key) const {
    auto it = fields_.find(key);
    return it == fields_.end() ? nullptr : &it->second;
  }
  const Field& required(const std::string& key) const {
    if (const Field* f = find(key)) return *f;
    throw ParseError(file_, 0, key,
                     "missing (a calibration file needs image_width, image_height, fx, fy, "
                     "cx, cy and distortion; docs/camera.md)");
  }
  double toNumber(const Field& f, const std::string& key, const std::string& text) const {
    if (auto v = parseFinite(text)) return *v;
    throw ParseError(file_, f.line, key, "expected a finite number, found '" + excerpt(text) + "'");
  }
  double number(const Field& f, const std::string& key) const {
    if (f.kind == Field::kList)
      throw ParseError(file_, f.line, key, "expected a number, found a list");
    if (f.kind != Field::kScalar)
      throw ParseError(file_, f.line, key, "expected a number, found '" + excerpt(f.text) + "'");
    return toNumber(f, key, f.text);
  }
  std::optional<double> optNumber(const std::string& key) const {
    if (const Field* f = find(key)) return number(*f, key);
    return std::nullopt;
  }
  long integer(const Field& f, const std::string& key, long min) const {
    const double v = number(f, key);
    if (v != std::floor(v) || v < static_cast<double>(min) || v > 1e12)
      throw ParseError(file_, f.line, key,
                       "expected a whole number >= " + std::to_string(min) + ", found " + f.text);
    return static_cast<long>(v);
  }
  std::optional<long> optInteger(const std::string& key, long min) const {
    if (const Field* f = find(key)) return integer(*f, key, min);
    return std::nullopt;
  }
  std::vector<double> list(const Field& f, const std::string& key) const {
    if (f.kind != Field::kList)
      throw ParseError(file_, f.line, key, "expected a list [k1, k2, p1, p2, k3]");
    std::vector<double> out;
    for (const auto& item : f.items) out.push_back(toNumber(f, key, item));
    return out;
  }
  std::optional<std::string> optString(const std::string& key) const {
    const Field* f = find(key);
    if (!f) return std::nullopt;
    if (f->kind == Field::kList || f->kind == Field::kOther)
      throw ParseError(file_, f->line, key, "expected a string");
    return f->text;
  }
  void fail(const std::string& key, const std::string& message) const {
    const Field* f = find(key);
    throw ParseError(file_, f ? f->line : 0, key, message);
  }

 private:
  Fields fields_;
  std::string file_;
};

CalibrationRecord interpret(const Reader& in, const std::string& file) {
  CalibrationRecord r;
  if (auto v = in.optInteger("dqmotion_calibration", 0); v && *v != kVersion)
    in.fail("dqmotion_calibration", "version " + std::to_string(*v) +
                                        " is not known (this dqmotion reads version " +
                                        std::to_string(kVersion) + ")");
  auto& k = r.intrinsics;
  k.width = static_cast<int>(in.integer(in.required("image_width"), "image_width", 1));
  k.height = static_cast<int>(in.integer(in.required("image_height"), "image_height", 1));
  if (k.width > 100000 || k.height > 100000)
    in.fail("image_width", "image size " + std::to_string(k.width) + "x" +
                               std::to_string(k.height) + " is too large");
  k.fx = in.number(in.required("fx"), "fx");
  k.fy = in.number(in.required("fy"), "fy");
  k.cx = in.number(in.required("cx"), "cx");
  k.cy = in.number(in.required("cy"), "cy");
  const auto d = in.list(in.required("distortion"), "distortion");
  if (d.size() != 4 && d.size() != 5)
    in.fail("distortion",
            "expected 5 coefficients k1, k2, p1, p2, k3 (OpenCV's order; or 4 without k3), found " +
                std::to_string(d.size()));
  k.k1 = d[0];
  k.k2 = d[1];
  k.p1 = d[2];
  k.p2 = d[3];
  k.k3 = d.size() == 5 ? d[4] : 0.0;
  if (auto problem = capture::intrinsicsProblem(k)) throw ParseError(file, 0, "", *problem);

  r.rms_px = in.optNumber("rms_px");
  if (r.rms_px && *r.rms_px < 0) in.fail("rms_px", "must not be negative");
  if (auto v = in.optInteger("views", 1)) r.views = static_cast<int>(*v);
  r.frames = in.optInteger("frames", 1);
  if (r.views && r.frames && *r.frames < *r.views)
    in.fail("frames", "fewer frames looked at (" + std::to_string(*r.frames) +
                          ") than views used (" + std::to_string(*r.views) + ")");
  if (auto b = in.optString("board")) {
    int cols = 0, rows = 0;
    char x = 0, extra = 0;
    if (std::sscanf(b->c_str(), "%d%c%d%c", &cols, &x, &rows, &extra) != 3 ||
        (x != 'x' && x != 'X') || cols < 2 || rows < 2)
      in.fail("board", "expected COLSxROWS inner corners (e.g. 9x6), found '" + excerpt(*b) + "'");
    r.board_cols = cols;
    r.board_rows = rows;
  }
  r.square_mm = in.optNumber("square_mm");
  if (r.square_mm && *r.square_mm <= 0) in.fail("square_mm", "must be positive");
  return r;
}

std::string num(double v) {
  return formatDouble(v);
}

}  // namespace

std::optional<CalibrationFormat> calibrationFormatFor(const std::filesystem::path& p) {
  const std::string ext = lower(p.extension().string());
  if (ext == ".yaml" || ext == ".yml") return CalibrationFormat::kYaml;
  if (ext == ".json") return CalibrationFormat::kJson;
  return std::nullopt;
}

std::string formatCalibration(const CalibrationRecord& r, CalibrationFormat format) {
  const auto& k = r.intrinsics;
  if (auto problem = capture::intrinsicsProblem(k))
    throw std::invalid_argument("calibration: " + *problem);
  const std::string board = r.board_cols && r.board_rows ? std::to_string(*r.board_cols) + "x" +
                                                               std::to_string(*r.board_rows)
                                                         : std::string();
  std::ostringstream s;
  if (format == CalibrationFormat::kJson) {
    nlohmann::ordered_json j;
    j["dqmotion_calibration"] = kVersion;
    j["image_width"] = k.width;
    j["image_height"] = k.height;
    // numbers as their shortest round-trip text (nlohmann writes doubles that way too)
    j["fx"] = k.fx;
    j["fy"] = k.fy;
    j["cx"] = k.cx;
    j["cy"] = k.cy;
    j["distortion"] = {k.k1, k.k2, k.p1, k.p2, k.k3};
    j["distortion_order"] = "k1, k2, p1, p2, k3 (OpenCV)";
    if (r.rms_px) j["rms_px"] = *r.rms_px;
    if (r.views) j["views"] = *r.views;
    if (r.frames) j["frames"] = *r.frames;
    if (!board.empty()) j["board"] = board;
    if (r.square_mm) j["square_mm"] = *r.square_mm;
    s << j.dump(2) << "\n";
    return s.str();
  }
  s << "# dqmotion camera calibration (docs/camera.md)\n";
  s << "dqmotion_calibration: " << kVersion << "\n";
  s << "image_width: " << k.width << "\n";
  s << "image_height: " << k.height << "\n";
  s << "fx: " << num(k.fx) << "\n";
  s << "fy: " << num(k.fy) << "\n";
  s << "cx: " << num(k.cx) << "\n";
  s << "cy: " << num(k.cy) << "\n";
  s << "distortion: [" << num(k.k1) << ", " << num(k.k2) << ", " << num(k.p1) << ", " << num(k.p2)
    << ", " << num(k.k3) << "]  # k1, k2, p1, p2, k3 (OpenCV's order)\n";
  if (r.rms_px) s << "rms_px: " << num(*r.rms_px) << "  # RMS reprojection error\n";
  if (r.views) s << "views: " << *r.views << "  # frames with the board, used\n";
  if (r.frames) s << "frames: " << *r.frames << "  # frames looked at\n";
  if (!board.empty()) s << "board: " << board << "  # inner corners, columns x rows\n";
  if (r.square_mm) s << "square_mm: " << num(*r.square_mm) << "\n";
  return s.str();
}

CalibrationRecord parseCalibration(std::string_view text, const std::string& file,
                                   CalibrationFormat format) {
  Fields fields =
      format == CalibrationFormat::kJson ? parseJson(text, file) : parseYaml(text, file);
  if (fields.empty()) throw ParseError(file, 0, "", "empty: not a calibration file");
  return interpret(Reader(std::move(fields), file), file);
}

void writeCalibrationFile(const std::filesystem::path& path, const CalibrationRecord& r) {
  const auto format = calibrationFormatFor(path);
  if (!format)
    throw std::invalid_argument(path.string() + ": a calibration file is .yaml, .yml or .json");
  const std::string text = formatCalibration(r, *format);
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

CalibrationRecord readCalibrationFile(const std::filesystem::path& path) {
  const std::string text = readFile(path.string());
  auto format = calibrationFormatFor(path);
  if (!format) {
    const auto t = trim(text);
    format = !t.empty() && t.front() == '{' ? CalibrationFormat::kJson : CalibrationFormat::kYaml;
  }
  return parseCalibration(text, path.string(), *format);
}

std::string calibrationSource(const std::filesystem::path& path, const CalibrationRecord& r) {
  std::string s = "calibration " + path.string();
  std::vector<std::string> parts;
  if (r.rms_px) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "rms %.3g px", *r.rms_px);
    parts.emplace_back(buf);
  }
  if (r.views) parts.push_back(std::to_string(*r.views) + (*r.views == 1 ? " view" : " views"));
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i == 0 ? " (" : ", ") + parts[i];
  if (!parts.empty()) s += ")";
  return s;
}

capture::CameraIntrinsics loadIntrinsics(const std::filesystem::path& path) {
  CalibrationRecord r = readCalibrationFile(path);
  r.intrinsics.source = calibrationSource(path, r);
  return r.intrinsics;
}

capture::CameraIntrinsics loadIntrinsics(const std::filesystem::path& path, int width, int height) {
  const capture::CameraIntrinsics k = loadIntrinsics(path);
  if (!capture::sameAspectRatio(k.width, k.height, width, height))
    throw ParseError(path.string(), 0, "",
                     "calibrated for " + std::to_string(k.width) + "x" + std::to_string(k.height) +
                         " images, the input is " + std::to_string(width) + "x" +
                         std::to_string(height) +
                         " (another aspect ratio): calibrate the camera at this size");
  return capture::scaledTo(k, width, height);
}

}  // namespace dqm::io
