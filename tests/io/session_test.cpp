// Tests for JSON sessions: full round trip (landmarks embedded or referenced, captures with gaps,
// key positions, motion definitions, view settings), defaults, and bad fields named by their
// JSON pointer.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/random_poses.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/session.hpp"

using namespace dqm;
using namespace dqm::io;

namespace {

capture::LandmarkFrame randomFrame(std::mt19937_64& rng, std::int64_t k) {
  std::uniform_real_distribution<double> u(0, 1);
  capture::LandmarkFrame f;
  f.t = static_cast<double>(k) / 30.0;
  f.frame = k;
  f.width = 640;
  f.height = 480;
  capture::PoseLandmarks p{};
  for (auto& l : p) l = {u(rng), u(rng), u(rng) - 0.5, u(rng)};
  f.pose = p;
  if (k % 2 == 0) {
    capture::HandLandmarks h{};
    for (auto& l : h) l = {u(rng), u(rng), u(rng) * 0.1};
    f.right_hand = h;
  }
  return f;
}

Session sampleSession() {
  std::mt19937_64 rng(21);
  Session s;
  s.created_by = "session_test";
  s.source = {"/tmp/video.mp4", 30, 640, 480};
  for (int k = 0; k < 5; ++k) s.landmarks.push_back(randomFrame(rng, k));
  SessionCapture c;
  c.name = "right-hand";
  c.part = "right-hand";
  c.kind = capture::PartKind::kHand;
  c.space = capture::Space::kSpatial;
  c.mode = "continuous";
  c.fps = 30;
  c.source = "/tmp/video.mp4";
  c.metadata = {{"threshold", "0.1"}, {"note", "unit test"}};
  for (int k = 0; k < 10; ++k) {
    SessionSample sm;
    sm.t = k / 30.0;
    sm.frame = k;
    if (k == 4) {
      sm.status = "missing hand";
    } else {
      sm.pose = test::randomPose(rng);
    }
    c.samples.push_back(sm);
  }
  c.key_positions.push_back({0.1, 3, test::randomPose(rng)});
  c.key_positions.push_back({0.2, 6, test::randomPose(rng)});
  s.captures.push_back(c);
  SessionCapture t;
  t.name = "table_4_1_femur";
  t.kind = capture::PartKind::kLimb;
  t.space = capture::Space::kPlanar;
  t.mode = "key-positions";
  t.key_positions.push_back({0, 0, test::randomPose(rng)});
  s.captures.push_back(t);
  MotionDefinition m;
  m.name = "interp-chord";
  m.capture = "right-hand";
  m.spec.method = motion::Method::kInterpolate;
  m.spec.degree = 3;
  m.spec.param = motion::Parametrization::kChord;
  m.spec.distance_radius = 100;
  m.samples = 201;
  s.motions.push_back(m);
  MotionDefinition l;
  l.name = "filter";
  l.capture = "right-hand";
  l.spec.method = motion::Method::kFit;
  l.spec.fit_controls = 6;
  l.spec.fit_tolerance = 0.05;
  s.motions.push_back(l);
  s.view.white_background = true;
  s.view.density_percent = 40;
  s.view.object_size_percent = 55;
  s.view.layers.object = true;
  s.view.layers.plots = true;
  s.view.shown_motions = {"filter"};
  s.view.selected_pose = 3;
  s.view.camera.target = Vec3(1, 2, 3);
  s.view.camera.distance = 900;
  s.view.camera.yaw_deg = 30;
  s.view.camera.pitch_deg = -10;
  s.view.camera.fov_deg = 50;
  return s;
}

void expectEqual(const Session& a, const Session& b) {
  EXPECT_EQ(a.schema_version, b.schema_version);
  EXPECT_EQ(a.created_by, b.created_by);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.landmark_file, b.landmark_file);
  ASSERT_EQ(a.landmarks.size(), b.landmarks.size());
  for (std::size_t i = 0; i < a.landmarks.size(); ++i) {
    const auto &x = a.landmarks[i], &y = b.landmarks[i];
    EXPECT_EQ(x.t, y.t);
    EXPECT_EQ(x.frame, y.frame);
    EXPECT_EQ(x.width, y.width);
    EXPECT_EQ(x.height, y.height);
    ASSERT_EQ(x.pose.has_value(), y.pose.has_value());
    for (std::size_t k = 0; x.pose && k < x.pose->size(); ++k) {
      EXPECT_EQ((*x.pose)[k].x, (*y.pose)[k].x);
      EXPECT_EQ((*x.pose)[k].visibility, (*y.pose)[k].visibility);
    }
    ASSERT_EQ(x.right_hand.has_value(), y.right_hand.has_value());
    for (std::size_t k = 0; x.right_hand && k < x.right_hand->size(); ++k)
      EXPECT_EQ((*x.right_hand)[k].z, (*y.right_hand)[k].z);
    EXPECT_EQ(x.left_hand.has_value(), y.left_hand.has_value());
  }
  ASSERT_EQ(a.captures.size(), b.captures.size());
  for (std::size_t i = 0; i < a.captures.size(); ++i) {
    const auto &x = a.captures[i], &y = b.captures[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.part, y.part);
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.space, y.space);
    EXPECT_EQ(x.mode, y.mode);
    EXPECT_EQ(x.fps, y.fps);
    EXPECT_EQ(x.source, y.source);
    EXPECT_EQ(x.metadata, y.metadata);
    ASSERT_EQ(x.samples.size(), y.samples.size());
    for (std::size_t k = 0; k < x.samples.size(); ++k) {
      EXPECT_EQ(x.samples[k].t, y.samples[k].t);
      EXPECT_EQ(x.samples[k].frame, y.samples[k].frame);
      EXPECT_EQ(x.samples[k].status, y.samples[k].status);
      ASSERT_EQ(x.samples[k].pose.has_value(), y.samples[k].pose.has_value());
      if (x.samples[k].pose) {
        EXPECT_EQ(x.samples[k].pose->array(), y.samples[k].pose->array());  // bit-exact
      }
    }
    ASSERT_EQ(x.key_positions.size(), y.key_positions.size());
    for (std::size_t k = 0; k < x.key_positions.size(); ++k) {
      EXPECT_EQ(x.key_positions[k].pose.array(), y.key_positions[k].pose.array());
      EXPECT_EQ(x.key_positions[k].frame, y.key_positions[k].frame);
    }
  }
  EXPECT_EQ(a.motions, b.motions);
  EXPECT_EQ(a.view, b.view);
}

ParseError errorOf(const std::string& text) {
  try {
    parseSession(text, "bad.json");
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no ParseError for " << text.substr(0, 300);
  return ParseError("", 0, "", "");
}

/// Serialise the sample session, apply a change to the JSON, and return the text.
template <class F>
std::string mutated(F f) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(formatSession(sampleSession()));
  f(j);
  return j.dump();
}

}  // namespace

TEST(Session, RoundTripEmbeddedLandmarks) {
  const Session s = sampleSession();
  for (bool pretty : {true, false}) {
    const std::string text = formatSession(s, pretty);
    EXPECT_TRUE(looksLikeSession(text));
    expectEqual(s, parseSession(text, "rt.json"));
  }
}

TEST(Session, RoundTripLandmarkReferenceAndFile) {
  Session s = sampleSession();
  s.landmarks.clear();
  s.landmark_file = "landmarks.jsonl";
  const auto path = std::filesystem::path(DQM_BINARY_DIR) / "session_test_rt.json";
  writeSession(path, s);
  expectEqual(s, readSession(path));
  std::filesystem::remove(path);
}

TEST(Session, MinimalSessionTakesDefaults) {
  const Session s =
      parseSession(R"({"schema":"dqmotion-session","schema_version":1})", "min.json");
  EXPECT_TRUE(s.captures.empty());
  EXPECT_EQ(s.view, ViewSettings{});
  EXPECT_EQ(s.view.object_size_percent, 70);  // the seed's default
}

TEST(Session, Detection) {
  EXPECT_TRUE(looksLikeSession("{\n \"schema\": \"dqmotion-session\","));
  EXPECT_FALSE(looksLikeSession("{\"t\": 0, \"frame\": 0}"));
  EXPECT_FALSE(looksLikeSession("label,q0"));
}

TEST(Session, WriterValidates) {
  Session s = sampleSession();
  s.motions[0].capture = "nope";
  EXPECT_THROW(formatSession(s), std::invalid_argument);
  s = sampleSession();
  s.captures[1].name = s.captures[0].name;
  EXPECT_THROW(formatSession(s), std::invalid_argument);
  s = sampleSession();
  s.captures[0].samples[0].pose.reset();
  EXPECT_THROW(formatSession(s), std::invalid_argument);
  s = sampleSession();
  s.landmark_file = "x.jsonl";
  EXPECT_THROW(formatSession(s), std::invalid_argument);
  s = sampleSession();
  s.view.density_percent = 0;
  EXPECT_THROW(formatSession(s), std::invalid_argument);
}

TEST(Session, BadFieldsNameTheirJsonPointer) {
  using J = nlohmann::ordered_json;
  struct Case {
    std::string text;
    std::string field;
  };
  const std::vector<Case> cases = {
      {mutated([](J& j) { j["schema"] = "other"; }), "/schema"},
      {mutated([](J& j) { j.erase("schema_version"); }), "/schema_version"},
      {mutated([](J& j) { j["schema_version"] = 2; }), "/schema_version"},
      {mutated([](J& j) { j["color"] = 1; }), "/color"},
      {mutated([](J& j) { j["source"]["fps"] = "fast"; }), "/source/fps"},
      {mutated([](J& j) { j["landmarks"]["file"] = "x.jsonl"; }), "/landmarks"},
      {mutated([](J& j) { j["landmarks"]["frames"][2]["pose"][5] = J::array({0.1, 0.2, 0.3}); }),
       "/landmarks/frames/2/pose/5"},
      {mutated([](J& j) { j["landmarks"]["frames"][0]["right_hand"][20][1] = "y"; }),
       "/landmarks/frames/0/right_hand/20/1"},
      {mutated([](J& j) { j["landmarks"]["frames"][1]["width"] = 0; }), "/landmarks/frames/1/width"},
      {mutated([](J& j) { j["captures"][0]["samples"][3]["pose"][2] = "x"; }),
       "/captures/0/samples/3/pose/2"},
      {mutated([](J& j) { j["captures"][0]["samples"][3]["pose"].erase(7); }),
       "/captures/0/samples/3/pose"},
      {mutated([](J& j) {
         j["captures"][0]["samples"][3]["pose"] = J::array({0, 0, 0, 0, 1, 2, 3, 4});
       }),
       "/captures/0/samples/3/pose"},
      {mutated([](J& j) { j["captures"][0]["samples"][4]["pose"] = nullptr; j["captures"][0]["samples"][5]["pose"] = nullptr; }),
       "/captures/0/samples/5/pose"},
      {mutated([](J& j) { j["captures"][0]["samples"][2]["status"] = "lost"; }),
       "/captures/0/samples/2/status"},
      {mutated([](J& j) { j["captures"][0]["samples"][2]["t"] = -1.0; }), "/captures/0/samples/2/t"},
      {mutated([](J& j) { j["captures"][0]["kind"] = "foot"; }), "/captures/0/kind"},
      {mutated([](J& j) { j["captures"][0]["space"] = 3; }), "/captures/0/space"},
      {mutated([](J& j) { j["captures"][0]["metadata"]["x"] = 1; }), "/captures/0/metadata/x"},
      {mutated([](J& j) { j["captures"][1].erase("name"); }), "/captures/1/name"},
      {mutated([](J& j) { j["captures"][1]["name"] = "right-hand"; }), "/captures/1/name"},
      {mutated([](J& j) { j["captures"][0]["key_positions"][1].erase("pose"); }),
       "/captures/0/key_positions/1/pose"},
      {mutated([](J& j) { j["motions"][0]["method"] = "spline"; }), "/motions/0/method"},
      {mutated([](J& j) { j["motions"][0]["degree"] = 2.5; }), "/motions/0/degree"},
      {mutated([](J& j) { j["motions"][0]["degree"] = 0; }), "/motions/0/degree"},
      {mutated([](J& j) { j["motions"][1]["parametrisation"] = "arc"; }), "/motions/1/parametrisation"},
      {mutated([](J& j) { j["motions"][1]["capture"] = "left-hand"; }), "/motions/1/capture"},
      {mutated([](J& j) { j["motions"][1]["distance_radius"] = 0; }), "/motions/1/distance_radius"},
      {mutated([](J& j) { j["view"]["density_percent"] = 101; }), "/view/density_percent"},
      {mutated([](J& j) { j["view"]["layers"]["object"] = "yes"; }), "/view/layers/object"},
      {mutated([](J& j) { j["view"]["camera"]["target"] = J::array({1, 2}); }), "/view/camera/target"},
      {mutated([](J& j) { j["view"]["shown_motions"][0] = "nope"; }), "/view/shown_motions/0"},
      {"[1, 2]", "/"},
  };
  for (const auto& c : cases) {
    const ParseError e = errorOf(c.text);
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_EQ(e.field(), c.field) << e.what();
  }
}

TEST(Session, SyntaxErrorsGiveTheLine) {
  std::string text = formatSession(sampleSession());
  // cut the file in the middle of line 40 (truncated)
  std::size_t pos = 0;
  for (int i = 0; i < 39; ++i) pos = text.find('\n', pos) + 1;
  const ParseError e = errorOf(text.substr(0, pos + 3));
  EXPECT_GE(e.line(), 40u);
  const ParseError e2 = errorOf("{\n\"schema\": \"dqmotion-session\",\n\"schema_version\": 1,,\n}");
  EXPECT_EQ(e2.line(), 3u);
  EXPECT_THROW(readSession("/nonexistent/s.json"), ParseError);
}

// ---- the streaming writer (issue 19 defect 8: no JSON tree of every sample, no whole-file string)

namespace {

Session longSession(std::size_t samples) {
  std::mt19937_64 rng(7);
  Session s = sampleSession();
  s.captures[0].name = "right \"hand\" \\ é ✓";  // escapes and UTF-8 pass through
  s.captures[0].metadata["tab\there"] = "line\nbreak\x01";
  s.captures[0].samples.clear();
  for (std::size_t k = 0; k < samples; ++k) {
    SessionSample sm;
    sm.t = static_cast<double>(k) / 30.0;
    sm.frame = static_cast<std::int64_t>(k);
    if (k % 97 == 5)
      sm.status = "missing pose";
    else
      sm.pose = test::randomPose(rng);
    s.captures[0].samples.push_back(sm);
  }
  s.motions[0].capture = s.motions[1].capture = s.captures[0].name;
  capture::HandLandmarks h{};
  for (auto& l : h) l = {0.25, 1e-300, -123456.789};
  s.landmarks[1].left_hand = h;
  return s;
}

}  // namespace

TEST(Session, StreamingWriterRoundTripsALongCapture) {
  const Session s = longSession(20000);
  const auto path = std::filesystem::path(DQM_BINARY_DIR) / "session_test_stream.json";
  for (bool pretty : {true, false}) {
    writeSession(path, s, pretty);
    const Session back = readSession(path);
    expectEqual(s, back);
    EXPECT_EQ(back.captures[0].name, s.captures[0].name);
    EXPECT_EQ(back.landmarks[1].left_hand->at(3).y, 1e-300);
    // the file is what formatSession gives, and nlohmann reads it as the same JSON
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text, formatSession(s, pretty));
    EXPECT_EQ(nlohmann::ordered_json::parse(text), nlohmann::ordered_json::parse(formatSession(back, !pretty)));
  }
  std::filesystem::remove(path);
}

TEST(Session, PrettySessionsHaveOneSamplePerLine) {
  const std::string text = formatSession(longSession(1000));
  std::size_t longest = 0, a = 0, samples = 0;
  while (a < text.size()) {
    const std::size_t b = text.find('\n', a);
    const std::string_view l(text.data() + a, (b == std::string::npos ? text.size() : b) - a);
    longest = std::max(longest, l.size());
    if (l.find("\"status\": ") != std::string_view::npos) ++samples;
    a = b == std::string::npos ? text.size() : b + 1;
  }
  EXPECT_EQ(samples, 1000u);
  EXPECT_LT(longest, 400u);  // no line near the readers' line limit, whatever the capture's length
}

TEST(Session, ANonFiniteNumberIsRefusedAndTheEarlierFileKept) {
  const auto dir = std::filesystem::path(DQM_BINARY_DIR) / "session_test_nonfinite";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = dir / "s.json";
  writeSession(path, sampleSession());
  const auto before = std::filesystem::file_size(path);
  Session s = longSession(5000);
  s.captures[0].samples[4000].t = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(writeSession(path, s), std::invalid_argument);
  EXPECT_EQ(std::filesystem::file_size(path), before);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);  // no temporary left beside it
  std::filesystem::remove_all(dir);
}

TEST(Session, EmbeddedWorldLandmarksRoundTripAndOldSessionsHaveNone) {
  // The camera frame is computed from the world landmarks (issue 12): a session that embeds its
  // landmark frames keeps them bit-exactly; frames without them (older sessions) stay without.
  Session s = sampleSession();
  ASSERT_FALSE(s.landmarks.empty());
  capture::LandmarkFrame& f = s.landmarks.front();
  ASSERT_TRUE(f.pose.has_value());
  capture::WorldLandmarks33 pw{};
  for (std::size_t i = 0; i < pw.size(); ++i) pw[i] = {0.01 * double(i), -0.5 + 1e-7 * double(i), 0.1 / 3};
  f.pose_world = pw;
  const Session back = parseSession(formatSession(s), "world.json");
  ASSERT_TRUE(back.landmarks.front().pose_world.has_value());
  for (std::size_t i = 0; i < pw.size(); ++i) {
    EXPECT_EQ((*back.landmarks.front().pose_world)[i].x, pw[i].x);
    EXPECT_EQ((*back.landmarks.front().pose_world)[i].y, pw[i].y);
    EXPECT_EQ((*back.landmarks.front().pose_world)[i].z, pw[i].z);
  }
  for (std::size_t k = 1; k < back.landmarks.size(); ++k) EXPECT_FALSE(back.landmarks[k].pose_world.has_value());
  // World landmarks of a part the frame does not have, or of the wrong count, are refused.
  const std::string noHand = mutated([](auto& j) {
    j["landmarks"]["frames"][0]["left_hand"] = nullptr;
    j["landmarks"]["frames"][0]["left_hand_world"] = nlohmann::ordered_json::array();
  });
  EXPECT_NE(std::string(errorOf(noHand).what()).find("left_hand_world"), std::string::npos);
  const std::string short33 = mutated([](auto& j) {
    j["landmarks"]["frames"][0]["pose_world"] = nlohmann::ordered_json::array({nlohmann::ordered_json::array({0, 0, 0})});
  });
  EXPECT_NE(std::string(errorOf(short33).what()).find("pose_world"), std::string::npos);
}
