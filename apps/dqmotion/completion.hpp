// dqmotion CLI: bash completion generated from the command line's own definition (issue 16
// item 4). `dqmotion --bash-completion` prints a script that completes the commands and, after a
// command, its options (and file names); the build writes it to
// share/bash-completion/completions/dqmotion.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace dqm::cli {

/// The bash completion script of `app` (its subcommands and their options).
std::string bashCompletion(const CLI::App& app);

/// Adds the hidden flag --bash-completion to `app`: prints bashCompletion(app) and exits 0.
void addCompletionFlag(CLI::App& app);

}  // namespace dqm::cli
