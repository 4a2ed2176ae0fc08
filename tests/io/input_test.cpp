// Tests for reading an input once, as a stream, within stated limits (issue 19 item 5,
// io/input.hpp): pipes and FIFO-like descriptors read like files, the format asked for wins over
// detection, content that holds no poses stops reading at once (/dev/zero), and the size and line
// limits give one clear error naming the input, the limit and the variable that raises it.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include "common/scratch_dir.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/input.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/pose_csv.hpp"
#include "dqm/io/session.hpp"

using namespace dqm;
using namespace dqm::io;
namespace fs = std::filesystem;

namespace {

const char* kKeysCsv =
    "# kind: key positions\n"
    "q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n"
    "0,0,0,1,0,0,0,0\n"
    "0,0,0.5,0.8660254037844386,1,2,0,0\n"
    "0,0,0.7071067811865476,0.7071067811865476,3,1,0,0\n";

fs::path scratch() { return dqm::testing::scratchDir("io_input"); }

fs::path writeFile(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

/// A pipe whose write end a thread fills with `text` and closes; the read end is named
/// /dev/fd/N (what a shell's <(...) gives). The writer never waits on the reader's timing: it
/// writes and closes, the reader reads to the end.
struct Pipe {
  int fds[2] = {-1, -1};
  std::thread writer;
  explicit Pipe(std::string text) {
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    writer = std::thread([w = fds[1], text = std::move(text)] {
      std::size_t off = 0;
      while (off < text.size()) {
        const ssize_t n = ::write(w, text.data() + off, text.size() - off);
        if (n <= 0) break;  // the reader closed early (EPIPE): stop
        off += static_cast<std::size_t>(n);
      }
      ::close(w);
    });
  }
  fs::path name() const { return "/dev/fd/" + std::to_string(fds[0]); }
  ~Pipe() {
    ::close(fds[0]);  // a writer still blocked gets EPIPE and ends
    writer.join();
  }
};

InputLimits limits(std::uint64_t bytes, std::uint64_t line) {
  InputLimits l;
  l.max_bytes = bytes;
  l.max_line = line;
  return l;
}

}  // namespace

TEST(Input, APipeIsReadOnceAndItsFormatDetected) {
  ::signal(SIGPIPE, SIG_IGN);
  Pipe p(kKeysCsv);
  const InputText in = readInput(p.name());
  EXPECT_FALSE(in.regular);
  EXPECT_TRUE(in.complete);
  EXPECT_EQ(in.format, FileFormat::kPoseCsv);
  EXPECT_EQ(in.text, kKeysCsv);
  const TrackSet set = tracksFromInput(in);
  ASSERT_EQ(set.tracks.size(), 1u);
  EXPECT_EQ(set.tracks[0].present(), 3u);
}

TEST(Input, ALargePipeIsReadWhole) {
  ::signal(SIGPIPE, SIG_IGN);
  std::string text = "q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n";
  for (int i = 0; i < 50000; ++i) text += "0,0,0,1," + std::to_string(i) + ",0,0,0\n";  // > 1 MiB
  Pipe p(text);
  const TrackSet set = readTracks(p.name());
  ASSERT_EQ(set.tracks.size(), 1u);
  EXPECT_EQ(set.tracks[0].present(), 50000u);
}

TEST(Input, TheFormatAskedForWinsOverDetection) {
  // more than the 64 KiB detection looks at before the header: not recognised, read with --format
  std::string text;
  while (text.size() < 70 * 1024) text += "# a long comment block before the header\n";
  text += std::string(kKeysCsv).substr(std::string(kKeysCsv).find('\n') + 1);
  const fs::path f = writeFile("long-comments.dat", text);
  const InputText detected = readInput(f);
  EXPECT_EQ(detected.format, FileFormat::kUnknown);
  EXPECT_FALSE(detected.complete);
  EXPECT_THROW(tracksFromInput(detected), ParseError);
  ConvertOptions o;
  o.format = formatFromName("csv");
  const TrackSet set = readTracks(f, o);
  ASSERT_EQ(set.tracks.size(), 1u);
  EXPECT_EQ(set.tracks[0].present(), 3u);
  // and a format that does not fit is that reader's error
  o.format = formatFromName("json");
  EXPECT_THROW(readTracks(writeFile("keys.csv", kKeysCsv), o), ParseError);
}

TEST(Input, TheExtensionIsTheFallbackForUnrecognisedContent) {
  const fs::path f = writeFile("broken.csv", "not,a,pose,header\n1,2,3,4\n");
  const InputText in = readInput(f);
  EXPECT_EQ(in.format, FileFormat::kPoseCsv);  // the pose CSV reader says what is wrong
  EXPECT_TRUE(in.complete);
}

TEST(Input, FormatNames) {
  EXPECT_EQ(formatFromName("auto"), FileFormat::kUnknown);
  EXPECT_EQ(formatFromName("CSV"), FileFormat::kPoseCsv);
  EXPECT_EQ(formatFromName("paper-table"), FileFormat::kPaperTable);
  EXPECT_EQ(formatFromName("jsonl"), FileFormat::kLandmarksJsonl);
  EXPECT_EQ(formatFromName("json"), FileFormat::kSessionJson);
  EXPECT_EQ(formatFromName("txt"), FileFormat::kSeedTxt);
  EXPECT_EQ(formatFromName("trc"), FileFormat::kTrc);
  EXPECT_THROW(formatFromName("mp4"), std::invalid_argument);
}

TEST(Input, DevZeroStopsAtOnceInsteadOfGrowing) {
  const InputText in = readInput("/dev/zero");
  EXPECT_FALSE(in.complete);
  EXPECT_EQ(in.format, FileFormat::kUnknown);
  EXPECT_LE(in.text.size(), 1u << 20);
  // asked to read it as a CSV, the line limit stops it
  try {
    (void)readInput("/dev/zero", FileFormat::kPoseCsv, limits(1u << 30, 4096));
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), "/dev/zero");
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(std::string(e.what()).find("line longer than the limit of 4 KiB"), std::string::npos) << e.what();
  }
}

TEST(Input, AnOverLongLineNamesTheFileTheLineTheLimitAndTheVariable) {
  std::string text = kKeysCsv;
  text += "0,0,0,1,0,0,0," + std::string(300, '0') + "\n";  // line 6
  const fs::path f = writeFile("long-line.csv", text);
  try {
    (void)readInput(f, FileFormat::kUnknown, limits(1u << 20, 100));
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), f.string());
    EXPECT_EQ(e.line(), 6u);
    const std::string w = e.what();
    EXPECT_NE(w.find("line longer than the limit of 100 bytes"), std::string::npos) << w;
    EXPECT_NE(w.find("DQMOTION_MAX_LINE_BYTES"), std::string::npos) << w;
  }
  // the same from a pipe (lines checked as the chunks arrive)
  ::signal(SIGPIPE, SIG_IGN);
  Pipe p(text);
  try {
    (void)readInput(p.name(), FileFormat::kUnknown, limits(1u << 20, 100));
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 6u) << e.what();
  }
}

TEST(Input, AnOverSizeInputNamesTheLimitAndTheVariable) {
  const fs::path f = writeFile("keys.csv", kKeysCsv);
  for (int pipe = 0; pipe < 2; ++pipe) {
    ::signal(SIGPIPE, SIG_IGN);
    std::optional<Pipe> p;
    if (pipe) p.emplace(kKeysCsv);
    const fs::path name = pipe ? p->name() : f;
    try {
      (void)readInput(name, FileFormat::kUnknown, limits(64, 1024));
      ADD_FAILURE() << "no error";
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), name.string());
      const std::string w = e.what();
      EXPECT_NE(w.find("input larger than the limit of 64 bytes"), std::string::npos) << w;
      EXPECT_NE(w.find("DQMOTION_MAX_INPUT_BYTES"), std::string::npos) << w;
    }
  }
  EXPECT_NO_THROW((void)readInput(f, FileFormat::kUnknown, limits(std::string(kKeysCsv).size(), 1024)));
}

TEST(Input, TheLimitsComeFromTheEnvironment) {
  ::setenv("DQMOTION_MAX_INPUT_BYTES", "3M", 1);
  ::setenv("DQMOTION_MAX_LINE_BYTES", "2048", 1);
  InputLimits l = InputLimits::fromEnvironment();
  EXPECT_EQ(l.max_bytes, 3u << 20);
  EXPECT_EQ(l.max_line, 2048u);
  ::setenv("DQMOTION_MAX_LINE_BYTES", "lots", 1);
  EXPECT_THROW(InputLimits::fromEnvironment(), std::invalid_argument);
  ::unsetenv("DQMOTION_MAX_INPUT_BYTES");
  ::unsetenv("DQMOTION_MAX_LINE_BYTES");
  l = InputLimits::fromEnvironment();
  EXPECT_EQ(l.max_bytes, kDefaultMaxInputBytes);
  EXPECT_EQ(l.max_line, kDefaultMaxLineBytes);
  EXPECT_EQ(parseByteSize("2G"), std::uint64_t{2} << 30);
  EXPECT_EQ(parseByteSize("64 KiB"), 64u << 10);
  EXPECT_EQ(parseByteSize("100"), 100u);
  EXPECT_THROW(parseByteSize("0"), std::invalid_argument);
  EXPECT_THROW(parseByteSize("99999999999999999999"), std::invalid_argument);
  EXPECT_THROW(parseByteSize("1T"), std::invalid_argument);
  EXPECT_EQ(describeBytes(kDefaultMaxInputBytes), "2 GiB");
  EXPECT_EQ(describeBytes(kDefaultMaxLineBytes), "1 MiB");
}

TEST(Input, ASessionOnOneLineHasOnlyTheSizeLimit) {
  Session s;
  SessionCapture c;
  c.name = "right-hand";
  for (int k = 0; k < 200; ++k) {
    SessionSample sm;
    sm.t = k / 30.0;
    sm.frame = k;
    sm.pose = DualQuaternion::identity();
    c.samples.push_back(sm);
  }
  s.captures.push_back(c);
  const fs::path f = writeFile("compact.json", formatSession(s, /*pretty=*/false));
  const InputText in = readInput(f, FileFormat::kUnknown, limits(1u << 20, 256));
  EXPECT_EQ(in.format, FileFormat::kSessionJson);
  EXPECT_EQ(tracksFromInput(in).tracks.at(0).present(), 200u);
}

TEST(Input, APaperTableFromAPipeNeedsItsName) {
  // the layout of a paper table comes from its file name: from a pipe it cannot be known
  ::signal(SIGPIPE, SIG_IGN);
  Pipe p("label,q0,q1,q2,q3,q00,q10,q20,q30\nP1,1,0,0,0,0,0,0,0\n");
  try {
    (void)readPoseCsv(readInput(p.name()));
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("file name"), std::string::npos) << e.what();
  }
}

TEST(Input, TheLandmarkReaderHasTheLineAndSizeLimits) {
  capture::LandmarkFrame f;
  f.width = 640;
  f.height = 480;
  capture::PoseLandmarks pose{};
  f.pose = pose;
  std::string text;
  for (int k = 0; k < 3; ++k) {
    f.t = k + 0.5;  // every line the same length
    f.frame = k;
    text += formatLandmarkLine(f) + "\n";
  }
  const fs::path p = writeFile("frames.jsonl", text);
  std::size_t lineBytes = 0;  // the longest line
  for (std::size_t a = 0, b; (b = text.find('\n', a)) != std::string::npos; a = b + 1) lineBytes = std::max(lineBytes, b - a);
  {
    LandmarkJsonlReader r(p.string(), limits(1u << 20, lineBytes));  // exactly fits
    int n = 0;
    while (r.next()) ++n;
    EXPECT_EQ(n, 3);
  }
  try {
    LandmarkJsonlReader r(p.string(), limits(1u << 20, lineBytes - 1));
    (void)r.next();
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(std::string(e.what()).find("DQMOTION_MAX_LINE_BYTES"), std::string::npos) << e.what();
  }
  try {
    LandmarkJsonlReader r(p.string(), limits(text.rfind('\n', text.size() - 2) + 1, 1u << 20));  // 2 lines
    EXPECT_TRUE(r.next());
    EXPECT_TRUE(r.next());
    (void)r.next();
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("DQMOTION_MAX_INPUT_BYTES"), std::string::npos) << e.what();
  }
}
