// dqmotion-studio: its command-line options, parsed with CLI11 like the CLI's (issue 16 item 4).
// The names and their checks are those the studio always had (--help lists them, with the
// script actions and the crash-journal rule as the footer).
#pragma once

#include <optional>
#include <string>

namespace dqm::studio {

struct StudioOptions {
  std::string script, screenshot, landmarks, import_file, journal;
  std::string frame, calibration;
  std::optional<double> fov;
  bool trace = false;
  int width = 1600, height = 1000;
};

/// Parses the command line. Returns the options, or sets `exitCode` and returns nullopt when the
/// studio must exit now: 0 after --help / --version, 1 for a bad or unknown option (the message
/// is printed). `defaultJournal` is --journal's default; `footer` ends --help.
std::optional<StudioOptions> parseStudioOptions(int argc, char** argv,
                                                const std::string& defaultJournal,
                                                const std::string& footer, int& exitCode);

}  // namespace dqm::studio
