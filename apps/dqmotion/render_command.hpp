// dqmotion render as a function (issue 17 item 4): what `dqmotion render` does, callable in the
// same process by the commands that draw pictures of what they made (`run`, `demo`), with the
// tracks they hold in memory instead of files they would read back.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "command_log.hpp"
#include "dqm/io/convert.hpp"

namespace dqm::cli {

/// The command's options (its flags, `dqmotion render --help`).
struct RenderOptions {
  std::vector<std::string> inputs;  ///< files (every format io reads; - = standard input)
  /// Inputs already in memory, each with the name a file would have given it (its stem).
  std::vector<std::pair<std::string, io::TrackSet>> sets;
  std::string format = "auto";  ///< of every input file (--format)
  std::string output;
  std::string view = "front";
  std::string size = "640x480";
  bool frames = false, object = false, trajectory = false, white = true, plot = false;
  std::string title;  ///< empty: from the inputs' names
  bool svg = false;   ///< with -o OUT.png: OUT.svg beside it
  bool no_grid = false;
  bool bare = false;  ///< only the 3D view (no title, legend, grid, scale bar, axes)
  bool keys = false, angles = false;
  double density = 100, object_size = 70;
  std::vector<std::string> motions;  ///< --motion requests ("bspline:3", "interpolate:3:chord")
  int samples = 100;
  double fps = 30;
};

/// Render the figure, plot or video `o` asks for. Returns the command's exit code (kOk, or kUsage
/// when an output would overwrite an input); throws std::invalid_argument for bad options or
/// input and render::RenderError when no GL context can be made.
int renderFigure(const RenderOptions& o, const CommandLog& log);

}  // namespace dqm::cli
