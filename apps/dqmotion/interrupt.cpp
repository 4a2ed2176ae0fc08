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


}  // namespace dqm::cli::interrupt
