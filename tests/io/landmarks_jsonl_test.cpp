#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <unistd.h>

#include "dqm/io/error.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/text.hpp"

using namespace dqm;
using namespace dqm::capture;
using namespace dqm::io;

namespace {
LandmarkFrame randomFrame(std::mt19937_64& rng, double t, std::int64_t frame) {
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  std::bernoulli_distribution present(0.7);
  LandmarkFrame f;
  f.t = t;
  f.frame = frame;
  f.width = 640;
  f.height = 480;
  if (present(rng)) {
    f.pose.emplace();
    for (auto& l : *f.pose) l = {u(rng), u(rng), u(rng) * 1e-3, u(rng)};
  }
  for (auto* h : {&f.left_hand, &f.right_hand})
    if (present(rng)) {
      h->emplace();
      for (auto& l : **h) l = {u(rng), u(rng), u(rng) / 7.0};
    }
  return f;
}

// randomFrame with metric world landmarks (issue 12) on most of the parts that are present.
LandmarkFrame randomWorldFrame(std::mt19937_64& rng, double t, std::int64_t frame) {
  LandmarkFrame f = randomFrame(rng, t, frame);
  std::uniform_real_distribution<double> m(-0.9, 0.9);
  std::bernoulli_distribution world(0.8);
  if (f.pose && world(rng)) {
    f.pose_world.emplace();
    for (auto& l : *f.pose_world) l = {m(rng), m(rng), m(rng) / 3.0};
  }
  for (auto [h, w] :
       {std::pair{&f.left_hand, &f.left_hand_world}, std::pair{&f.right_hand, &f.right_hand_world}})
    if (*h && world(rng)) {
      w->emplace();
      for (auto& l : **w) l = {m(rng) / 9.0, m(rng) / 9.0, m(rng) / 30.0};
    }
  return f;
}

template <std::size_t N>
void expectSameWorld(const std::optional<std::array<WorldLandmark, N>>& a,
                     const std::optional<std::array<WorldLandmark, N>>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a)
    for (std::size_t i = 0; i < N; ++i) {
      EXPECT_EQ((*a)[i].x, (*b)[i].x);
      EXPECT_EQ((*a)[i].y, (*b)[i].y);
      EXPECT_EQ((*a)[i].z, (*b)[i].z);
    }
}

void expectSame(const LandmarkFrame& a, const LandmarkFrame& b) {
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  ASSERT_EQ(a.pose.has_value(), b.pose.has_value());
  if (a.pose)
    for (std::size_t i = 0; i < a.pose->size(); ++i) {
      EXPECT_EQ((*a.pose)[i].x, (*b.pose)[i].x);
      EXPECT_EQ((*a.pose)[i].y, (*b.pose)[i].y);
      EXPECT_EQ((*a.pose)[i].z, (*b.pose)[i].z);
      EXPECT_EQ((*a.pose)[i].visibility, (*b.pose)[i].visibility);
    }
  for (auto [ha, hb] : {std::pair{&a.left_hand, &b.left_hand}, std::pair{&a.right_hand, &b.right_hand}}) {
    ASSERT_EQ(ha->has_value(), hb->has_value());
    if (*ha)
      for (std::size_t i = 0; i < (*ha)->size(); ++i) {
        EXPECT_EQ((**ha)[i].x, (**hb)[i].x);
        EXPECT_EQ((**ha)[i].y, (**hb)[i].y);
        EXPECT_EQ((**ha)[i].z, (**hb)[i].z);
      }
  }
  expectSameWorld(a.pose_world, b.pose_world);
  expectSameWorld(a.left_hand_world, b.left_hand_world);
  expectSameWorld(a.right_hand_world, b.right_hand_world);
}

std::string validLine(double t = 0.5, std::int64_t frame = 3) {
  LandmarkFrame f;
  f.t = t;
  f.frame = frame;
  f.width = 640;
  f.height = 480;
  f.pose.emplace();
  f.right_hand.emplace();
  return formatLandmarkLine(f);
}

// Parse `text` and expect a ParseError at (line, field).
void expectError(const std::string& text, std::size_t line, const std::string& field) {
  try {
    parseLandmarksJsonl(text, "f.jsonl");
    ADD_FAILURE() << "no error for: " << text.substr(0, 120);
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), "f.jsonl");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

std::filesystem::path tempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("dqm_landmarks_" + std::to_string(::getpid()) + name);
}
}  // namespace

TEST(LandmarksJsonl, ExactFormat) {
  LandmarkFrame f;
  f.t = 0.25;
  f.frame = 7;
  f.width = 1280;
  f.height = 720;
  const std::string s = formatLandmarkLine(f);
  EXPECT_EQ(s, "{\"t\":0.25,\"frame\":7,\"width\":1280,\"height\":720,\"pose\":null,"
               "\"left_hand\":null,\"right_hand\":null}");
  f.right_hand.emplace();
  (*f.right_hand)[0] = {0.5, 0.25, -0.125};
  const std::string h = formatLandmarkLine(f);
  EXPECT_NE(h.find("\"right_hand\":[[0.5,0.25,-0.125],[0,0,0],"), std::string::npos);
  // Whitespace and key order of other writers are fine.
  const auto g = parseLandmarkLine(
      R"({ "right_hand": null, "left_hand": null, "pose": null, "height": 480, "width": 640, "frame": 0, "t": 1 })");
  EXPECT_EQ(g.width, 640);
  EXPECT_FALSE(g.pose);
}

TEST(LandmarksJsonl, RoundTripIsExact) {
  std::mt19937_64 rng(3);
  std::vector<LandmarkFrame> frames;
  for (int k = 0; k < 200; ++k) frames.push_back(randomFrame(rng, k / 30.0 + 1e-7 * k, k * 2));
  std::string text;
  for (const auto& f : frames) text += formatLandmarkLine(f) + "\n";
  const auto back = parseLandmarksJsonl(text);
  ASSERT_EQ(back.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) expectSame(frames[i], back[i]);

  const auto path = tempPath("rt.jsonl");
  writeLandmarksJsonl(path.string(), frames);
  const auto fromFile = readLandmarksJsonl(path.string());
  ASSERT_EQ(fromFile.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) expectSame(frames[i], fromFile[i]);
  // Streaming reader: same frames, line numbers.
  LandmarkJsonlReader r(path.string());
  std::size_t n = 0;
  while (auto f = r.next()) {
    expectSame(frames[n], *f);
    ++n;
    EXPECT_EQ(r.line(), n);
  }
  EXPECT_EQ(n, frames.size());
  std::filesystem::remove(path);
}

TEST(LandmarksJsonl, CrlfAndNoFinalNewlineAndUnknownKeys) {
  const std::string a = validLine(0.0, 0), b = validLine(1.0, 1);
  EXPECT_EQ(parseLandmarksJsonl(a + "\r\n" + b + "\r\n").size(), 2u);
  EXPECT_EQ(parseLandmarksJsonl(a + "\n" + b).size(), 2u);  // complete last line without '\n'
  const std::string extra = replaced(a, "{", "{\"world_pose\":[1,2],");
  EXPECT_EQ(parseLandmarksJsonl(extra + "\n").size(), 1u);
  EXPECT_TRUE(parseLandmarksJsonl("").empty());
}

TEST(LandmarksJsonl, StrictValidationNamesLineAndField) {
  const std::string ok = validLine(0.0, 0) + "\n";
  const std::string line = validLine(0.5, 1);
  // Wrong array sizes.
  expectError(ok + replaced(line, "\"pose\":[[0,0,0,0],", "\"pose\":[") + "\n", 2, "pose");
  expectError(ok + replaced(line, "\"pose\":[[0,0,0,0],", "\"pose\":[[0,0,0],") + "\n", 2, "pose[0]");
  expectError(ok + replaced(line, "\"right_hand\":[[0,0,0],", "\"right_hand\":[[0,0,0,0],") + "\n", 2,
              "right_hand[0]");
  expectError(ok + replaced(line, "\"right_hand\":[[0,0,0],", "\"right_hand\":[") + "\n", 2, "right_hand");
  expectError(ok + replaced(line, "\"left_hand\":null", "\"left_hand\":{}") + "\n", 2, "left_hand");
  expectError(ok + replaced(line, "\"left_hand\":null", "\"left_hand\":[[0,0,0]]") + "\n", 2, "left_hand");
  // Non-numbers and non-finite numbers.
  expectError(ok + replaced(line, "\"pose\":[[0,0,0,0],[0,0,0,0],", "\"pose\":[[0,0,0,0],[0,\"0.5\",0,0],") + "\n",
              2, "pose[1][1]");
  expectError(ok + replaced(line, "\"pose\":[[0,0,0,0],", "\"pose\":[[0,0,0,null],") + "\n", 2, "pose[0][3]");
  // (nlohmann's parser itself rejects 1e400 as an overflow, before fields are known.)
  expectError(ok + replaced(line, "\"right_hand\":[[0,0,0],", "\"right_hand\":[[0,0,1e400],") + "\n", 2, "");
  expectError(ok + replaced(line, "\"t\":0.5", "\"t\":NaN") + "\n", 2, "");  // not JSON at all
  expectError(ok + replaced(line, "\"t\":0.5", "\"t\":\"0.5\"") + "\n", 2, "t");
  // Missing keys.
  expectError(ok + replaced(line, ",\"right_hand\":[", ",\"rightHand\":[") + "\n", 2, "right_hand");
  expectError(ok + replaced(line, "\"t\":0.5,", "") + "\n", 2, "t");
  expectError(ok + replaced(line, ",\"pose\":[", ",\"poses\":[") + "\n", 2, "pose");
  // Integers.
  expectError(ok + replaced(line, "\"frame\":1", "\"frame\":1.5") + "\n", 2, "frame");
  expectError(ok + replaced(line, "\"frame\":1", "\"frame\":-1") + "\n", 2, "frame");
  expectError(ok + replaced(line, "\"width\":640", "\"width\":0") + "\n", 2, "width");
  expectError(ok + replaced(line, "\"height\":480", "\"height\":4800000000") + "\n", 2, "height");
  // Time order, empty lines, non-objects, truncation.
  expectError(validLine(2.0, 0) + "\n" + validLine(1.0, 1) + "\n", 2, "t");
  expectError(ok + "\n" + line + "\n", 2, "");
  expectError(ok + "[1,2,3]\n", 2, "");
  expectError(ok + line.substr(0, line.size() / 2), 2, "");
  try {
    parseLandmarksJsonl(ok + line.substr(0, 100), "f.jsonl");
    ADD_FAILURE();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  // A complete but wrong last line is reported as what it is, not as truncated.
  try {
    parseLandmarksJsonl(ok + replaced(line, "\"frame\":1", "\"frame\":-1"), "f.jsonl");
    ADD_FAILURE();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.field(), "frame");
  }
}

TEST(LandmarksJsonl, FilesAndWriterErrors) {
  EXPECT_THROW(readLandmarksJsonl("/nonexistent/dir/x.jsonl"), ParseError);
  const auto path = tempPath("trunc.jsonl");
  {
    std::ofstream out(path);
    out << validLine(0, 0) << "\n" << validLine(1, 1).substr(0, 300);
  }
  try {
    readLandmarksJsonl(path.string());
    ADD_FAILURE();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
  std::filesystem::remove(path);
  LandmarkFrame bad;
  bad.width = 640;
  bad.height = 480;
  bad.pose.emplace();
  (*bad.pose)[4].z = std::nan("");
  EXPECT_THROW(formatLandmarkLine(bad), std::invalid_argument);
  EXPECT_THROW(LandmarkJsonlWriter("/nonexistent/dir/x.jsonl"), std::runtime_error);
}

TEST(LandmarksJsonl, WriterReplacesTheFileOnlyWhenClosed) {
  // issue 19: the tracker's landmark file is written to a temporary and renamed when whole; an
  // exception while writing (or a crash) leaves the earlier file as it was
  const auto dir = std::filesystem::path(DQM_BINARY_DIR) / ("jsonl_atomic_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "prev.jsonl").string();
  std::mt19937_64 rng(5);
  std::vector<LandmarkFrame> earlier;
  for (int k = 0; k < 206; ++k) earlier.push_back(randomFrame(rng, k / 30.0, k));
  writeLandmarksJsonl(path, earlier);
  try {
    LandmarkJsonlWriter w(path);
    w.write(randomFrame(rng, 0, 0));
    w.flush();
    EXPECT_EQ(parseLandmarksJsonl(readFile(path), path).size(), 206u);  // not yet replaced
    throw std::runtime_error("the tracker failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(parseLandmarksJsonl(readFile(path), path).size(), 206u);
  {
    LandmarkJsonlWriter w(path);
    for (int k = 0; k < 3; ++k) w.write(randomFrame(rng, k, k));
    w.close();
  }
  EXPECT_EQ(parseLandmarksJsonl(readFile(path), path).size(), 3u);
  {  // a normal scope end commits
    LandmarkJsonlWriter w(path);
    w.write(randomFrame(rng, 0, 0));
  }
  EXPECT_EQ(parseLandmarksJsonl(readFile(path), path).size(), 1u);
  std::size_t names = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++names;
  EXPECT_EQ(names, 1u);  // no temporary, no lock file
  std::filesystem::remove_all(dir);
}

// ---- The metric world landmarks (issue 12 item 3) ----

TEST(LandmarksJsonl, WorldLandmarksExactFormat) {
  LandmarkFrame f;
  f.t = 0.25;
  f.frame = 7;
  f.width = 1280;
  f.height = 720;
  f.pose.emplace();
  f.right_hand.emplace();
  const std::string without = formatLandmarkLine(f);
  EXPECT_EQ(without.find("world"), std::string::npos);  // no world landmarks: no new keys at all
  f.pose_world.emplace();
  (*f.pose_world)[0] = {0.5, -0.25, 0.125};
  f.right_hand_world.emplace();
  (*f.right_hand_world)[20] = {-0.03125, 0.0625, 1e-3};
  const std::string s = formatLandmarkLine(f);
  // The old keys come first, unchanged; the world keys follow in the order pose, left, right.
  EXPECT_EQ(s.substr(0, without.size() - 1), without.substr(0, without.size() - 1));
  EXPECT_NE(s.find(",\"pose_world\":[[0.5,-0.25,0.125],[0,0,0],"), std::string::npos) << s;
  EXPECT_NE(s.find(",[0,0,0],[-0.03125,0.0625,0.001]]}"), std::string::npos) << s;
  EXPECT_LT(s.find("\"pose_world\""), s.find("\"right_hand_world\""));
  EXPECT_EQ(s.find("left_hand_world"), std::string::npos);
  const auto back = parseLandmarkLine(s);
  expectSame(f, back);
}

TEST(LandmarksJsonl, RoundTripWithAndWithoutWorldLandmarksIsExact) {
  std::mt19937_64 rng(11);
  std::vector<LandmarkFrame> frames;
  int withWorld = 0;
  for (int k = 0; k < 300; ++k) {
    frames.push_back(k % 3 == 2 ? randomFrame(rng, k / 30.0, k)
                                : randomWorldFrame(rng, k / 30.0, k));
    withWorld += frames.back().pose_world.has_value() + frames.back().left_hand_world.has_value();
  }
  EXPECT_GT(withWorld, 100);
  std::string text;
  for (const auto& f : frames) text += formatLandmarkLine(f) + "\n";
  const auto back = parseLandmarksJsonl(text);
  ASSERT_EQ(back.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) expectSame(frames[i], back[i]);

  const auto path = tempPath("world_rt.jsonl");
  writeLandmarksJsonl(path.string(), frames);
  LandmarkJsonlReader r(path.string());
  std::size_t n = 0;
  while (auto f = r.next()) expectSame(frames[n++], *f);
  EXPECT_EQ(n, frames.size());
  std::filesystem::remove(path);
}

TEST(LandmarksJsonl, OldFilesWithoutWorldLandmarksReadAsBefore) {
  // A line as written before the world keys existed (and as written now for a frame without
  // them): every world field absent; an explicit null reads the same.
  std::string pose = "[";
  for (int i = 0; i < 33; ++i) pose += std::string(i ? "," : "") + "[0.5,0.25,-0.001,0.9]";
  pose += "]";
  std::string hand = "[";
  for (int i = 0; i < 21; ++i) hand += std::string(i ? "," : "") + "[0.4,0.6,0.01]";
  hand += "]";
  const std::string old = "{\"t\":0.5,\"frame\":3,\"width\":640,\"height\":480,\"pose\":" + pose +
                          ",\"left_hand\":" + hand + ",\"right_hand\":null}";
  const auto f = parseLandmarkLine(old, "old.jsonl", 1);
  ASSERT_TRUE(f.pose && f.left_hand);
  EXPECT_FALSE(f.right_hand);
  EXPECT_EQ((*f.pose)[32].visibility, 0.9);
  EXPECT_EQ((*f.left_hand)[20].z, 0.01);
  EXPECT_FALSE(f.pose_world);
  EXPECT_FALSE(f.left_hand_world);
  EXPECT_FALSE(f.right_hand_world);
  EXPECT_EQ(formatLandmarkLine(f), old);  // and written back byte for byte
  const auto nulls = parseLandmarkLine(replaced(
      old, "}", ",\"pose_world\":null,\"left_hand_world\":null,\"right_hand_world\":null}"));
  EXPECT_FALSE(nulls.pose_world || nulls.left_hand_world || nulls.right_hand_world);
  EXPECT_EQ(formatLandmarkLine(nulls), old);
  // A right_hand_world key with its hand null is no old file: see BadWorldLandmarks.
  EXPECT_EQ(parseLandmarksJsonl(old + "\n" + old + "\n").size(), 2u);
}

TEST(LandmarksJsonl, BadWorldLandmarksNameLineAndField) {
  LandmarkFrame f;
  f.t = 0.5;
  f.frame = 1;
  f.width = 640;
  f.height = 480;
  f.pose.emplace();
  f.left_hand.emplace();
  f.pose_world.emplace();
  f.left_hand_world.emplace();
  const std::string ok = validLine(0.0, 0) + "\n";
  const std::string line = formatLandmarkLine(f);
  const std::string pw = "\"pose_world\":[[0,0,0],", lw = "\"left_hand_world\":[[0,0,0],";
  // Shapes.
  expectError(ok + replaced(line, pw, "\"pose_world\":[") + "\n", 2, "pose_world");
  expectError(ok + replaced(line, pw, "\"pose_world\":[[0,0,0,0],") + "\n", 2, "pose_world[0]");
  expectError(ok + replaced(line, pw, "\"pose_world\":[[0,0],") + "\n", 2, "pose_world[0]");
  expectError(ok + replaced(line, pw, "\"pose_world\":[0,") + "\n", 2, "pose_world[0]");
  expectError(ok + replaced(line, lw, "\"left_hand_world\":[[0,0,0],[0,0,0],") + "\n", 2,
              "left_hand_world");
  expectError(ok + replaced(line, "\"pose_world\":[", "\"pose_world\":{},\"x\":[") + "\n", 2,
              "pose_world");
  expectError(ok + replaced(line, "\"left_hand_world\":[", "\"left_hand_world\":7,\"x\":[") + "\n",
              2, "left_hand_world");
  // Non-numbers and non-finite values.
  expectError(ok + replaced(line, lw, "\"left_hand_world\":[[0,\"0.1\",0],") + "\n", 2,
              "left_hand_world[0][1]");
  expectError(ok + replaced(line, pw, "\"pose_world\":[[0,0,null],") + "\n", 2, "pose_world[0][2]");
  expectError(ok + replaced(line, pw, "\"pose_world\":[[0,0,1e400],") + "\n", 2, "");  // overflow
  expectError(ok + replaced(line, pw, "\"pose_world\":[[0,0,Infinity],") + "\n", 2,
              "");  // not JSON
  // World landmarks of a part that is not there.
  expectError(ok + replaced(line, "\"left_hand\":[", "\"left_hand\":null,\"x\":[") + "\n", 2,
              "left_hand_world");
  std::string rw = "[";
  for (int i = 0; i < 21; ++i) rw += std::string(i ? "," : "") + "[0,0,0]";
  rw += "]";
  expectError(ok + replaced(line, "}", ",\"right_hand_world\":" + rw + "}") + "\n", 2,
              "right_hand_world");
  // Through a file: the reader names the file and the line.
  const auto path = tempPath("world_bad.jsonl");
  {
    std::ofstream out(path);
    out << ok << line << "\n"
        << replaced(line, "\"t\":0.5", "\"t\":0.6") << "\n"
        << replaced(replaced(line, "\"t\":0.5", "\"t\":0.7"), lw,
                    "\"left_hand_world\":[[0,0,\"z\"],")
        << "\n";
  }
  try {
    readLandmarksJsonl(path.string());
    ADD_FAILURE();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.line(), 4u);
    EXPECT_EQ(e.field(), "left_hand_world[0][2]");
  }
  std::filesystem::remove(path);
  // The writer refuses what the reader would refuse.
  LandmarkFrame bad = f;
  (*bad.pose_world)[3].y = std::numeric_limits<double>::infinity();
  EXPECT_THROW(formatLandmarkLine(bad), std::invalid_argument);
  bad = f;
  (*bad.left_hand_world)[20].x = std::nan("");
  EXPECT_THROW(formatLandmarkLine(bad), std::invalid_argument);
  bad = f;
  bad.pose.reset();
  EXPECT_THROW(formatLandmarkLine(bad), std::invalid_argument);
  bad = f;
  bad.right_hand_world.emplace();
  EXPECT_THROW(formatLandmarkLine(bad), std::invalid_argument);
}
