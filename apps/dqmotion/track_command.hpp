// dqmotion track as a function (issue 17 item 4): what `dqmotion track` does, callable in the
// same process by the commands that track what they are given (`run`, `demo`).
#pragma once

#include <string>

#include "command_log.hpp"

#if DQM_HAVE_VISION
#include "source_options.hpp"

namespace dqm::cli {

/// The command's options (its flags, `dqmotion track --help`).
struct TrackArgs {
  std::string input, output, overlay, models;
  int complexity = 1;
  bool no_hands = false;
  long max_frames = 0;
  vision::SourceOptions source;  ///< --fps, --width, --height (source_options.hpp)
  bool progress = true;          ///< the progress lines on stderr (the command's; callers log)
};

/// Track `a.input` into the landmark file `a.output` (and the overlay video). Returns the
/// command's exit code: kOk, kUsage (a bad output name), kRuntime (a camera lost: the frames
/// before it are kept), or interrupt::exitCode() after SIGINT / SIGTERM (what was kept is said).
/// Throws vision::MediaError / ModelError for an input or model that cannot be read.
int trackToFile(const TrackArgs& a, const CommandLog& log);

}  // namespace dqm::cli
#endif
