// The frame-source options shared by the commands that read video, images or a camera (track,
// calibrate): --fps for image folders, --width / --height asked of a camera.
#pragma once

#include <CLI/CLI.hpp>

#include "dqm/vision/source.hpp"

namespace dqm::cli {

inline void addSourceOptions(CLI::App& app, vision::SourceOptions& so) {
  app.add_option("--fps", so.fps, "frame rate of an image folder (default 30)")->check(CLI::PositiveNumber);
  app.add_option("--width", so.width, "requested camera width");
  app.add_option("--height", so.height, "requested camera height");
}

}  // namespace dqm::cli
