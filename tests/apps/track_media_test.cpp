// End-to-end: `dqmotion track` on damaged media (issue 19 item 10). A video cut short says how
// many of the container's frames were read ("the video ended after N of its M frames: the file is
// truncated or damaged", the studio's words: vision/tracked_stream.hpp) and exits 0 with the
// frames it read; a damaged video does not flood stderr with codec messages; an undecodable image
// of a folder is a named missing frame while every other frame keeps its own landmarks and number.
// Needs Debian's opencv-doc sample media and the model cache.
//
// Usage: apps_track_media_test --dqmotion=PATH [gtest flags]
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli_files.hpp"
#include "common/progress_lines.hpp"
#include "common/scratch_dir.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/vision/models.hpp"

using namespace dqm;
namespace fs = std::filesystem;

namespace {

std::string g_dqmotion;
const fs::path kMedia = "/usr/share/doc/opencv-doc/examples/data";

fs::path workDir() {
  return dqm::testing::scratchDir("apps_track_media");
}

using dqm::testing::slurp;
bool haveModels() { return dqm::testing::haveTrackerModels(); }

struct CliRun {
  int rc;
  std::string out, err;
};

CliRun run(const std::string& args, const std::string& env = "") {
  const fs::path out = workDir() / "stdout.txt", err = workDir() / "stderr.txt";
  const std::string cmd =
      env + " '" + g_dqmotion + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

std::vector<capture::LandmarkFrame> frames(const fs::path& p) {
  io::LandmarkJsonlReader r(p.string());
  std::vector<capture::LandmarkFrame> v;
  while (auto f = r.next()) v.push_back(*f);
  return v;
}

// stderr's lines other than progress lines (those come and go with the machine's speed)
std::size_t lines(const std::string& s) { return dqm::test::nonProgressLines(s); }

TEST(TrackMedia, CutVideoSaysHowManyFramesItRead) {
  if (!fs::exists(kMedia / "vtest.avi")) GTEST_SKIP() << "opencv-doc sample video missing";
  if (!haveModels()) GTEST_SKIP() << "no model cache (scripts/fetch-models)";
  const std::string whole = slurp(kMedia / "vtest.avi");
  const fs::path cut = workDir() / "cut.avi", out = workDir() / "cut.jsonl";
  std::ofstream(cut, std::ios::binary) << whole.substr(0, whole.size() / 20);  // ~40 of 795 frames
  const CliRun r =
      run("track '" + cut.string() + "' -o '" + out.string() + "' --complexity 0 --no-hands");
  EXPECT_EQ(r.rc, 0) << r.err;
  const auto f = frames(out);
  ASSERT_GT(f.size(), 0u) << r.err;
  EXPECT_LT(f.size(), 795u);
  EXPECT_NE(r.err.find("warning: the video ended after " + std::to_string(f.size()) +
                       " of its 795 frames: the file is truncated or damaged"),
            std::string::npos)
      << r.err;
  EXPECT_LE(lines(r.err), 3u) << r.err;  // the warning, no codec messages
}

TEST(TrackMedia, WholeVideoHasNoWarning) {
  if (!fs::exists(kMedia / "vtest.avi")) GTEST_SKIP() << "opencv-doc sample video missing";
  if (!haveModels()) GTEST_SKIP() << "no model cache (scripts/fetch-models)";
  const fs::path out = workDir() / "limited.jsonl";
  // --frames stops early on purpose: no warning
  const CliRun r = run("track '" + (kMedia / "vtest.avi").string() + "' -o '" + out.string() +
                       "' --complexity 0 --no-hands --frames 5");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(frames(out).size(), 5u);
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

TEST(TrackMedia, UndecodableImageIsAMissingFrameOthersKeepTheirOwn) {
  if (!fs::exists(kMedia / "messi5.jpg")) GTEST_SKIP() << "opencv-doc sample media missing";
  if (!haveModels()) GTEST_SKIP() << "no model cache (scripts/fetch-models)";
  const fs::path dir = workDir() / "folder", lone = workDir() / "lone";
  fs::create_directories(dir);
  fs::create_directories(lone);
  fs::copy_file(kMedia / "messi5.jpg", dir / "a.jpg");
  std::ofstream(dir / "b.jpg", std::ios::binary) << "\xff\xd8\xff not a JPEG at all";
  fs::copy_file(kMedia / "messi5.jpg", dir / "c.jpg");
  fs::copy_file(kMedia / "messi5.jpg", lone / "a.jpg");
  const fs::path out = workDir() / "folder.jsonl", outLone = workDir() / "lone.jsonl";
  const CliRun r =
      run("track '" + dir.string() + "' -o '" + out.string() + "' --complexity 0 --no-hands");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + (dir / "b.jpg").string() +
                       ": cannot decode the image; its frame is missing"),
            std::string::npos)
      << r.err;
  const auto f = frames(out);
  ASSERT_EQ(f.size(), 2u) << r.err;
  EXPECT_EQ(f[0].frame, 0);
  EXPECT_EQ(f[1].frame, 2);  // its own number: frame 1 is the missing image
  // Frame 0 keeps its landmarks (it was lost before): the same as tracking its image alone.
  ASSERT_EQ(
      run("track '" + lone.string() + "' -o '" + outLone.string() + "' --complexity 0 --no-hands")
          .rc,
      0);
  const auto g = frames(outLone);
  ASSERT_EQ(g.size(), 1u);
  ASSERT_EQ(f[0].pose.has_value(), g[0].pose.has_value());
  if (g[0].pose) {
    for (std::size_t i = 0; i < g[0].pose->size(); ++i) {
      EXPECT_EQ((*f[0].pose)[i].x, (*g[0].pose)[i].x) << i;
      EXPECT_EQ((*f[0].pose)[i].y, (*g[0].pose)[i].y) << i;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.starts_with("--dqmotion=")) g_dqmotion = a.substr(11);
  }
  if (g_dqmotion.empty()) {
    std::fprintf(stderr, "usage: apps_track_media_test --dqmotion=PATH_TO_DQMOTION\n");
    return 2;
  }
  return RUN_ALL_TESTS();
}
