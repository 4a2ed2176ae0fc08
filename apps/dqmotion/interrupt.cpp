// dqmotion CLI: SIGINT / SIGTERM as a request to stop (interrupt.hpp).
#include "interrupt.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <thread>

#include <sys/wait.h>

namespace dqm::cli::interrupt {
namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void onSignal(int sig) {
  if (g_signal == 0) g_signal = sig;  // only this: the loops do the rest
}

}  // namespace

void install() {
  static const bool installed = [] {
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    return true;
  }();
  (void)installed;
}

bool requested() {
  return g_signal != 0;
}

int signal() {
  return static_cast<int>(g_signal);
}

std::string signalName() {
  switch (g_signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return g_signal ? "signal " + std::to_string(static_cast<int>(g_signal)) : "";
  }
}

int exitCode() {
  return g_signal ? 128 + static_cast<int>(g_signal) : 0;
}

int waitChild(pid_t pid) {
  bool forwarded = false;
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0 && errno != EINTR) return -1;
    if (!forwarded && requested()) {
      kill(pid, signal());
      forwarded = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a poll, not a deadline
  }
}

}  // namespace dqm::cli::interrupt
