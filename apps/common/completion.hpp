// Bash completion generated from a CLI11 command line's own definition (issue 16 item 4), for
// both apps: `dqmotion --bash-completion` and `dqmotion-studio --bash-completion` print a script
// that completes the commands (where the app has them), then a command's options, an option's
// values where its type name lists them ("camera|pixels"), and file names otherwise. The builds
// write them to share/bash-completion/completions/<program>.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace dqm::cli {

/// The bash completion script of `app`, registered for the command `program`.
std::string bashCompletion(const CLI::App& app, const std::string& program);

/// Adds the hidden flag --bash-completion to `app`: prints bashCompletion(app, program), exits 0.
void addCompletionFlag(CLI::App& app, const std::string& program);

}  // namespace dqm::cli
