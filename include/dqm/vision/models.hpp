// dqmotion vision: where MediaPipe's model files are (design §5).
//
// The one lookup rule (scripts/fetch-models applies the same):
//   1. an explicit directory (the --models option),
//   2. else the DQM_MODEL_DIR environment variable,
//   3. else $HOME/.cache/dqmotion/models.
#pragma once

#include <filesystem>
#include <string>

namespace dqm::vision {

/// The model directory by the rule above (`explicitDir` empty = not given). Does not check it.
std::filesystem::path modelDirectory(const std::filesystem::path& explicitDir = {});

/// The full path of `file` (e.g. "pose_detection.tflite") in `dir`. Throws ModelError with the
/// command to run when the file is missing.
std::filesystem::path modelFile(const std::filesystem::path& dir, const std::string& file);

/// The pose landmark model for complexity 0 (lite), 1 (full), 2 (heavy); invalid_argument otherwise.
std::string poseLandmarkModelName(int complexity);

}  // namespace dqm::vision
