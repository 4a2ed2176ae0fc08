// dqmotion models: where the tracker's model files go and how to fetch them (issue 16 item 2).
// The models are not part of the package: they stay in the user's cache, found by the one rule of
// dqm/vision/models.hpp (--models, else $DQM_MODEL_DIR, else ~/.cache/dqmotion/models), which
// scripts/fetch-models (installed as <prefix>/share/dqmotion/fetch-models) applies too.
// Exit 0 when every file is there; with --check, 2 when one is missing.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <spdlog/spdlog.h>

#include "command.hpp"
#include "data_dir.hpp"
#if DQM_HAVE_VISION
#include "dqm/vision/models.hpp"
#endif

namespace dqm::cli {
namespace {

namespace fs = std::filesystem;

struct ModelsArgs {
  std::string models;
  bool check = false;
};

#if DQM_HAVE_VISION
/// The script that fetches them: installed beside the data, or scripts/ of a source tree.
fs::path fetchScript() {
  std::error_code ec;
  for (const fs::path& d : dataDirs())
    for (const fs::path& p :
         {d.parent_path() / "fetch-models", d.parent_path() / "scripts" / "fetch-models"})
      if (fs::is_regular_file(p, ec)) return p;
  return {};
}

int runModels(const ModelsArgs& a) {
  const fs::path dir = vision::modelDirectory(a.models);
  const char* why = !a.models.empty() ? "--models"
                    : std::getenv("DQM_MODEL_DIR") && *std::getenv("DQM_MODEL_DIR")
                        ? "$DQM_MODEL_DIR"
                        : "the default; set DQM_MODEL_DIR or --models to change it";
  std::cout << "Model folder: " << dir.string() << " (" << why << ")\n";
  // what the tracker loads (src/vision/holistic.cpp): pose detection, one pose landmark model per
  // --complexity (0 lite, 1 full, 2 heavy), and the hand models
  const std::vector<std::string> files = {
      "pose_detection.tflite",          vision::poseLandmarkModelName(0),
      vision::poseLandmarkModelName(1), vision::poseLandmarkModelName(2),
      "hand_landmark_full.tflite",      "hand_recrop.tflite"};
  std::size_t missing = 0;
  std::error_code ec;
  for (const auto& f : files) {
    const fs::path p = dir / f;
    const bool ok = fs::is_regular_file(p, ec);
    std::cout << "  " << f << ": "
              << (ok ? std::to_string(fs::file_size(p, ec)) + " bytes" : "missing") << "\n";
    if (!ok) ++missing;
  }
  if (missing == 0) {
    std::cout << "All " << files.size() << " model files are present.\n";
    return kOk;
  }
  const fs::path script = fetchScript();
  std::cout << missing << " of " << files.size()
            << " model files missing. Fetch them (MediaPipe Holistic's "
            << "models, Apache-2.0, from the npm package @mediapipe/holistic; needs npm) with:\n  "
            << (script.empty() ? std::string("scripts/fetch-models (in a dqmotion source tree)")
                               : script.string())
            << (a.models.empty() ? "" : " --models " + dir.string()) << "\n";
  return a.check ? kBadInput : kOk;
}
#endif

Registrar reg_models(
    "models", "Where the tracker's model files go, which are there, and how to fetch them", 90,
    [](CLI::App& app) -> Handler {
      auto a = std::make_shared<ModelsArgs>();
      app.footer(
          "The MediaPipe models are not installed with dqmotion: they live in a cache folder\n"
          "($DQM_MODEL_DIR, else ~/.cache/dqmotion/models) that fetch-models fills.\n\n"
          "Examples:\n"
          "  dqmotion models\n"
          "  dqmotion models --models /data/models --check");
      app.add_option("--models", a->models,
                     "Model folder (default: $DQM_MODEL_DIR, else ~/.cache/dqmotion/models)");
      app.add_flag("--check", a->check, "Exit 2 when a model file is missing");
#if DQM_HAVE_VISION
      return [a] { return runModels(*a); };
#else
      return [] {
        spdlog::error(
            "dqmotion models: this build has no tracker (no vision library): it needs no "
            "models");
        return static_cast<int>(kRuntime);
      };
#endif
    });

}  // namespace
}  // namespace dqm::cli
