// needs:
// The asan preset's leak check (design §6): proves that LeakSanitizer really runs in the sanitizer
// test run. A child built with the same flags loses a heap block; run with the environment ctest
// gives this test (the asan test preset sets ASAN_OPTIONS=detect_leaks=1...), it must fail with
// LeakSanitizer's report, and a child that frees everything must pass. In a build without
// AddressSanitizer the test is skipped.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

#if defined(__SANITIZE_ADDRESS__)
#define DQM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DQM_ASAN 1
#endif
#endif

namespace {
struct ChildRun {
  int status = 0;
  std::string output;
};
[[maybe_unused]] ChildRun runChild(const char* arg) {
  const std::string cmd = std::string(DQM_LEAK_CHILD) + " " + arg + " 2>&1";
  ChildRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p)) r.output += buf.data();
  r.status = ::pclose(p);
  return r;
}
}  // namespace

TEST(LeakCheck, LeakSanitizerReportsALeakInTheSanitizerBuild) {
#ifndef DQM_ASAN
  GTEST_SKIP() << "not an AddressSanitizer build";
#else
  const char* opts = std::getenv("ASAN_OPTIONS");
  std::printf("ASAN_OPTIONS=%s\n", opts ? opts : "(unset)");
  const ChildRun clean = runChild("clean");
  EXPECT_EQ(clean.status, 0) << clean.output;
  const ChildRun leak = runChild("leak");
  EXPECT_NE(leak.status, 0) << "a leaking program passed: leak detection is off\n" << leak.output;
  EXPECT_NE(leak.output.find("ERROR: LeakSanitizer: detected memory leaks"), std::string::npos) << leak.output;
  EXPECT_EQ(leak.output.find("LeakSanitizer has encountered a fatal error"), std::string::npos) << leak.output;
  if (leak.output.find("detected memory leaks") != std::string::npos)
    std::printf("leak check: LeakSanitizer is active (it reported the planted 4096-byte leak)\n");
#endif
}
