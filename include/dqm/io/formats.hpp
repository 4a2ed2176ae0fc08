// dqmotion io: which file format is this? Inputs are recognised from their CONTENT (a file's first
// bytes), outputs from the EXTENSION of the name asked for (design §7). Commands read an input once
// and detect from its first 64 KiB, with `--format` and the extension as the other sources
// (io/input.hpp).
//
// Content rules, tried in this order:
//   TRC          first line starts `PathFileType`
//   SessionJson  a JSON object whose "schema" is "dqmotion-session"
//   LandmarksJsonl  first line a JSON object with "t", "frame" and one of "pose"/"left_hand"/
//                "right_hand" (one landmark frame per line)
//   SeedTxt      first line one of the seed app's headers (`continuous motion`, ...)
//   PaperTable   after `#` comments, the header `label,q0,q1,q2,q3,q00,q10,q20,q30`
//   PoseCsv      after `#` comments, a header holding one complete column set: dq
//                (q1..q4,q0_1..q0_4), quat (qx,qy,qz,qw,x,y,z), euler (rx,ry,rz,x,y,z) or matrix
//                (m00..m23), or the points table of `capture --points` (kPointsCsvHeader)
//   Gltf         a .glb by its magic `glTF` (an output: refused as input)
//   Video/Image  by magic bytes (MP4/MOV `ftyp`, AVI `RIFF....AVI `, Matroska/WebM, PNG, JPEG)
// Extensions: .csv PoseCsv, .json SessionJson, .jsonl LandmarksJsonl, .txt SeedTxt, .trc Trc,
// .mp4/.avi/.mov/.mkv/.webm Video, .png/.jpg/.jpeg Image, .mot/.sto Mot, .bvh Bvh and .glb/.gltf
// Gltf (written only).
#pragma once

#include <filesystem>
#include <string>

namespace dqm::io {

enum class FileFormat {
  kUnknown,
  kPoseCsv,
  kPaperTable,
  kLandmarksJsonl,
  kSessionJson,
  kSeedTxt,
  kTrc,
  kVideo,
  kImage,
  kMot,  ///< OpenSim .mot / .sto (joint angles): an output only (io/mot.hpp)
  kBvh,  ///< Biovision .bvh (the body skeleton): an output only (io/bvh.hpp)
  kGltf,  ///< glTF 2.0 .glb (binary) / .gltf (JSON): an output only (io/gltf.hpp)
};

/// "pose CSV", "paper table", "landmark JSONL", "session JSON", "seed .txt", "OpenSim TRC",
/// "video", "image", "unknown".
std::string toString(FileFormat f);

/// Recognise a format from the first bytes of a file (see the rules above).
FileFormat detectFormat(const std::string& head);
/// Read the first 64 KiB of `path` and detect; throws ParseError(path, 0, "", "cannot open file").
FileFormat detectInputFormat(const std::filesystem::path& path);
/// Format for an output name from its extension (case-insensitive); Unknown if none matches.
FileFormat outputFormatFromExtension(const std::filesystem::path& path);

/// The header of a joint points table (`dqmotion capture --points`): one row per frame and joint,
/// x, y, z in the file's frame (its `# frame:` / `# units:` comments); read by convert.hpp.
inline constexpr const char* kPointsCsvHeader = "t,frame,part,x,y,z,status";

/// True if the column names (already split and trimmed) hold one complete pose CSV column set.
bool hasPoseColumnSet(const std::string& headerLine);

}  // namespace dqm::io
