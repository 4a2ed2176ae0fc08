// Small helpers shared by the end-to-end tests of the dqmotion commands: a file's whole content,
// and whether the tracker's model cache is there (tests that track skip without it).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dqm/vision/models.hpp"

namespace dqm::testing {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The pose models `dqmotion track` needs at complexity 0 are in the model cache.
inline bool haveTrackerModels() {
  const std::filesystem::path d = vision::modelDirectory();
  return std::filesystem::exists(d / "pose_detection.tflite") && std::filesystem::exists(d / "pose_landmark_lite.tflite");
}

}  // namespace dqm::testing
