// dqmotion CLI: SIGINT / SIGTERM as a request to stop (issue 19 item 3). `track`, `capture` and
// `run` install() the handlers at their start; the handler only records the signal (a
// sig_atomic_t). Their loops check requested() once per frame (or input), finish that frame, close
// every output as on a normal end, say what was kept and return exitCode(): 130 after SIGINT,
// 143 after SIGTERM (128 + the signal, the shell's convention). Signals after the first are
// recorded and ignored. The handlers are installed with SA_RESTART, so a signal does not break
// the system calls in progress (file reads and writes, waitpid).
#pragma once

#include <string>

#include <sys/types.h>

namespace dqm::cli::interrupt {

/// Installs the SIGINT and SIGTERM handlers (once; later calls do nothing).
void install();
/// True once SIGINT or SIGTERM has arrived.
bool requested();
/// The first signal received (SIGINT or SIGTERM), or 0.
int signal();
/// "SIGINT" / "SIGTERM".
std::string signalName();
/// 128 + signal(): 130 (SIGINT), 143 (SIGTERM); 0 when none arrived.
int exitCode();

}  // namespace dqm::cli::interrupt
