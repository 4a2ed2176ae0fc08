// Tests for the crash-safe recording journal (dqm/io/journal.hpp, design §6).
#include "dqm/io/journal.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "common/random_poses.hpp"
#include "dqm/capture/recorder.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/landmarks_jsonl.hpp"

namespace fs = std::filesystem;
using namespace dqm;
using namespace dqm::io;

namespace {

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("dqm_journal_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
void spit(const fs::path& p, std::string_view bytes) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

JournalMeta sampleMeta() {
  JournalMeta m;
  m.what = "key position capture";
  m.mode = "spatial";
  m.body_part = "right hand";
  m.streams = {"right hand", "right upper arm"};
  m.source = "camera 0";
  m.fps = 60;
  m.width = 640;
  m.height = 480;
  m.extra = {{"threshold", "0.1"}, {"radius", "100"}};
  return m;
}

capture::LandmarkFrame randomFrame(std::mt19937_64& rng, std::int64_t k) {
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  capture::LandmarkFrame f;
  f.t = static_cast<double>(k) / 60.0;
  f.frame = k;
  f.width = 640;
  f.height = 480;
  const unsigned parts = static_cast<unsigned>(rng() % 64);  // bits 3-5: the world landmarks
  if (parts & 1u) {
    f.pose.emplace();
    for (auto& l : *f.pose) l = {u(rng), u(rng), u(rng), u(rng)};
  }
  for (auto [bit, hand] : {std::pair{2u, &f.left_hand}, std::pair{4u, &f.right_hand}})
    if (parts & bit) {
      hand->emplace();
      for (auto& l : **hand) l = {u(rng), u(rng), u(rng)};
    }
  if (parts & 8u)
    for (auto& l : f.pose_world.emplace()) l = {u(rng), u(rng), u(rng)};
  for (auto [bit, hand] : {std::pair{16u, &f.left_hand_world}, std::pair{32u, &f.right_hand_world}})
    if (parts & bit)
      for (auto& l : hand->emplace()) l = {u(rng), u(rng), u(rng)};
  return f;
}

bool sameFrame(const capture::LandmarkFrame& a, const capture::LandmarkFrame& b) {
  auto eqPose = [](const auto& x, const auto& y) {
    if (x.has_value() != y.has_value()) return false;
    if (!x) return true;
    return std::memcmp(x->data(), y->data(), sizeof(*x)) == 0;  // bit-exact
  };
  return a.t == b.t && a.frame == b.frame && a.width == b.width && a.height == b.height &&
         eqPose(a.pose, b.pose) && eqPose(a.left_hand, b.left_hand) && eqPose(a.right_hand, b.right_hand) &&
         eqPose(a.pose_world, b.pose_world) && eqPose(a.left_hand_world, b.left_hand_world) &&
         eqPose(a.right_hand_world, b.right_hand_world);
}

bool sameRecord(const JournalRecord& a, const JournalRecord& b) {
  if (a.index() != b.index()) return false;
  if (const auto* f = std::get_if<capture::LandmarkFrame>(&a)) return sameFrame(*f, std::get<capture::LandmarkFrame>(b));
  if (const auto* e = std::get_if<JournalEvent>(&a)) {
    const auto& o = std::get<JournalEvent>(b);
    return e->t == o.t && e->text == o.text;
  }
  const JournalPose& p = std::visit(
      [](const auto& v) -> const JournalPose& {
        if constexpr (std::is_base_of_v<JournalPose, std::decay_t<decltype(v)>>) return v;
        else throw std::logic_error("unreachable");
      },
      a);
  const JournalPose& q = std::visit(
      [](const auto& v) -> const JournalPose& {
        if constexpr (std::is_base_of_v<JournalPose, std::decay_t<decltype(v)>>) return v;
        else throw std::logic_error("unreachable");
      },
      b);
  return p.stream == q.stream && p.t == q.t && p.frame == q.frame && p.pose.array() == q.pose.array();
}

/// A mixed sequence of n records.
std::vector<JournalRecord> randomRecords(std::mt19937_64& rng, int n) {
  std::vector<JournalRecord> out;
  for (int k = 0; k < n; ++k) {
    switch (rng() % 4) {
      case 0:
        out.emplace_back(randomFrame(rng, k));
        break;
      case 1:
        out.emplace_back(JournalPose{static_cast<std::uint32_t>(rng() % 2), k / 60.0, k, test::randomPose(rng)});
        break;
      case 2: {
        JournalKeyPosition key;
        key.stream = 0;
        key.t = k / 60.0;
        key.frame = k;
        key.pose = test::randomPose(rng);
        out.emplace_back(key);
        break;
      }
      default:
        out.emplace_back(JournalEvent{k / 60.0, "event " + std::to_string(k)});
    }
  }
  return out;
}

JournalOptions quietOptions() {
  JournalOptions o;
  o.background_flush = false;
  return o;
}

}  // namespace

TEST(Crc32, StandardCheckValues) {
  // Check values of CRC-32/ISO-HDLC (the zlib / PNG / Ethernet CRC).
  EXPECT_EQ(crc32(std::string_view("")), 0x00000000u);
  EXPECT_EQ(crc32(std::string_view("a")), 0xE8B7BE43u);
  EXPECT_EQ(crc32(std::string_view("123456789")), 0xCBF43926u);
  EXPECT_EQ(crc32(std::string_view("The quick brown fox jumps over the lazy dog")), 0x414FA339u);
}

TEST(Crc32, ChainsAndDetectsEverySingleBitFlip) {
  std::mt19937_64 rng(7);
  std::string s(257, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xFF);
  const std::uint32_t whole = crc32(s);
  for (std::size_t cut : {0u, 1u, 100u, 256u, 257u})
    EXPECT_EQ(crc32(std::string_view(s).substr(cut), crc32(std::string_view(s).substr(0, cut))), whole);
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int b = 0; b < 8; ++b) {
      std::string t = s;
      t[i] = static_cast<char>(t[i] ^ (1 << b));
      ASSERT_NE(crc32(t), whole) << i << ":" << b;  // CRC-32 detects all single-bit errors
    }
}

TEST(Journal, RoundTripIsBitExactAndClosed) {
  TempDir dir;
  std::mt19937_64 rng(1);
  const auto records = randomRecords(rng, 300);
  const JournalMeta meta = sampleMeta();
  {
    auto w = JournalWriter::create(dir / "a.dqj", meta);
    for (const auto& r : records) w.append(r);
    EXPECT_EQ(w.recordsWritten(), 301u);
    w.close();
    EXPECT_FALSE(w.isOpen());
    w.close();  // idempotent
  }
  const auto rep = replayJournal(dir / "a.dqj");
  EXPECT_EQ(rep.tail, JournalTail::kClosed);
  EXPECT_EQ(rep.dropped_bytes, 0u);
  EXPECT_TRUE(rep.problem.empty());
  EXPECT_EQ(rep.valid_bytes, fs::file_size(dir / "a.dqj"));
  ASSERT_EQ(rep.records.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) EXPECT_TRUE(sameRecord(rep.records[i], records[i])) << i;
  EXPECT_EQ(rep.meta.what, meta.what);
  EXPECT_EQ(rep.meta.mode, meta.mode);
  EXPECT_EQ(rep.meta.body_part, meta.body_part);
  EXPECT_EQ(rep.meta.streams, meta.streams);
  EXPECT_EQ(rep.meta.source, meta.source);
  EXPECT_EQ(rep.meta.fps, meta.fps);
  EXPECT_EQ(rep.meta.width, meta.width);
  EXPECT_EQ(rep.meta.height, meta.height);
  EXPECT_EQ(rep.meta.extra, meta.extra);
  EXPECT_EQ(rep.meta.started.size(), 20u);  // filled by the writer: YYYY-MM-DDTHH:MM:SSZ

  // The convenience views partition the records.
  std::size_t n = rep.frames().size() + rep.poses(0).size() + rep.poses(1).size() + rep.keyPositions().size() +
                  rep.events().size();
  EXPECT_EQ(n, records.size());
  // The same bytes replayed from memory give the same answer.
  const auto mem = replayJournalBytes(slurp(dir / "a.dqj"));
  EXPECT_EQ(mem.records.size(), records.size());
  EXPECT_EQ(mem.tail, JournalTail::kClosed);
}

TEST(Journal, OpenJournalOfALiveWriterHasEverythingFlushed) {
  TempDir dir;
  std::mt19937_64 rng(2);
  const auto records = randomRecords(rng, 50);
  auto w = JournalWriter::create(dir / "live.dqj", sampleMeta(), quietOptions());
  for (const auto& r : records) w.append(r);
  w.flush();
  fs::copy_file(dir / "live.dqj", dir / "copy.dqj");  // what a crash right now would leave
  const auto rep = replayJournal(dir / "copy.dqj");
  EXPECT_EQ(rep.tail, JournalTail::kOpen);
  EXPECT_EQ(rep.records.size(), records.size());
  EXPECT_EQ(rep.dropped_bytes, 0u);
}

TEST(Journal, EveryTruncationOfTheTailIsDetectedAndDropped) {
  TempDir dir;
  std::mt19937_64 rng(3);
  const auto records = randomRecords(rng, 12);
  {
    auto w = JournalWriter::create(dir / "t.dqj", sampleMeta(), quietOptions());
    for (const auto& r : records) w.append(r);
    w.flush();
    fs::copy_file(dir / "t.dqj", dir / "open.dqj");
  }
  const std::string bytes = slurp(dir / "open.dqj");
  const auto full = replayJournalBytes(bytes);
  ASSERT_EQ(full.records.size(), records.size());
  // Record boundaries, from the prefix lengths that replay as Open.
  std::size_t metaEnd = 0;
  std::size_t lastBoundary = 0;
  std::size_t seen = 0;
  for (std::size_t cut = bytes.size(); cut-- > 16;) {
    JournalReplay r;
    try {
      r = replayJournalBytes(std::string_view(bytes).substr(0, cut));
    } catch (const ParseError&) {
      // Only a cut inside the meta record may make the file unreadable.
      metaEnd = std::max(metaEnd, cut);
      continue;
    }
    ++seen;
    ASSERT_EQ(r.valid_bytes + r.dropped_bytes, cut);
    ASSERT_LE(r.records.size(), records.size());
    for (std::size_t i = 0; i < r.records.size(); ++i) ASSERT_TRUE(sameRecord(r.records[i], records[i])) << cut;
    if (r.tail == JournalTail::kOpen) {
      ASSERT_EQ(r.dropped_bytes, 0u);
      if (!lastBoundary) lastBoundary = cut;
    } else {
      ASSERT_EQ(r.tail, JournalTail::kTorn) << cut << " " << r.problem;
      ASSERT_GT(r.dropped_bytes, 0u);
      ASSERT_FALSE(r.problem.empty());
    }
  }
  EXPECT_GT(seen, bytes.size() / 2);
  EXPECT_GT(lastBoundary, metaEnd);
  // A cut one byte short of the end loses exactly the final record.
  const auto r = replayJournalBytes(std::string_view(bytes).substr(0, bytes.size() - 1));
  EXPECT_EQ(r.tail, JournalTail::kTorn);
  EXPECT_EQ(r.records.size(), records.size() - 1);
}

TEST(Journal, EveryCorruptByteOfTheFinalRecordIsDetected) {
  TempDir dir;
  std::mt19937_64 rng(4);
  std::vector<JournalRecord> records = randomRecords(rng, 8);
  records.emplace_back(randomFrame(rng, 99));  // a big final record
  {
    auto w = JournalWriter::create(dir / "c.dqj", sampleMeta(), quietOptions());
    for (const auto& r : records) w.append(r);
    w.flush();
    fs::copy_file(dir / "c.dqj", dir / "open.dqj");
  }
  const std::string bytes = slurp(dir / "open.dqj");
  const std::size_t lastStart =
      replayJournalBytes(std::string_view(bytes).substr(0, bytes.size() - 1)).valid_bytes;
  for (std::size_t i = lastStart; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    const auto r = replayJournalBytes(bad);
    ASSERT_NE(r.tail, JournalTail::kOpen) << i;  // never misread as a good record
    ASSERT_NE(r.tail, JournalTail::kClosed) << i;
    ASSERT_EQ(r.records.size(), records.size() - 1) << i;
    ASSERT_EQ(r.valid_bytes, lastStart);
  }
  // Corruption in the middle drops the record and everything after it, and says where.
  const std::size_t mid = replayJournalBytes(std::string_view(bytes).substr(0, lastStart - 1)).valid_bytes;
  std::string bad = bytes;
  bad[mid + 12] = static_cast<char>(bad[mid + 12] ^ 0x01);
  const auto r = replayJournalBytes(bad);
  EXPECT_EQ(r.tail, JournalTail::kCorrupt);
  EXPECT_EQ(r.records.size(), records.size() - 2);
  EXPECT_EQ(r.valid_bytes + r.dropped_bytes, bytes.size());
  EXPECT_NE(r.problem.find("CRC"), std::string::npos) << r.problem;
}

TEST(Journal, ForeignAndBrokenFilesGiveOneClearError) {
  TempDir dir;
  EXPECT_THROW(replayJournal(dir / "missing.dqj"), ParseError);
  spit(dir / "empty.dqj", "");
  EXPECT_THROW(replayJournal(dir / "empty.dqj"), ParseError);
  spit(dir / "text.dqj", "label,q0,q1,q2,q3,q00,q10,q20,q30\nA,1,2,3,4,5,6,7,8\n");
  try {
    replayJournal(dir / "text.dqj");
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.field(), "header");
    EXPECT_NE(std::string(e.what()).find("text.dqj"), std::string::npos);
  }
  // The right header but the meta record cut off.
  { auto w = JournalWriter::create(dir / "m.dqj", sampleMeta()); }
  const std::string good = slurp(dir / "m.dqj");
  EXPECT_THROW(replayJournalBytes(good.substr(0, 16)), ParseError);
  EXPECT_THROW(replayJournalBytes(good.substr(0, 40)), ParseError);
  // Wrong version.
  std::string v2 = good;
  v2[8] = 2;
  try {
    replayJournalBytes(v2);
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.field(), "version");
  }
}

TEST(Journal, RecordWithGoodCrcButBadContentIsAnErrorNotCrashDamage) {
  // Hand-craft a record of an unknown type with a correct CRC: a foreign or newer file.
  TempDir dir;
  { auto w = JournalWriter::create(dir / "x.dqj", sampleMeta()); }
  std::string bytes = slurp(dir / "x.dqj");
  bytes.resize(bytes.size() - 13);  // drop the End record
  auto put32 = [](std::string& s, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  };
  std::string rec;
  put32(rec, 0x524A5144u);
  std::string body;
  put32(body, 3);
  body.push_back(static_cast<char>(42));  // type 42
  body += "abc";
  rec += body;
  put32(rec, crc32(body));
  try {
    replayJournalBytes(bytes + rec, "x.dqj");
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.field(), "record 2");
    EXPECT_NE(std::string(e.what()).find("unknown record type 42"), std::string::npos) << e.what();
  }
  // A pose record of the wrong size.
  std::string rec2;
  put32(rec2, 0x524A5144u);
  std::string body2;
  put32(body2, 8);
  body2.push_back(static_cast<char>(3));
  body2 += std::string(8, '\0');
  rec2 += body2;
  put32(rec2, crc32(body2));
  EXPECT_THROW(replayJournalBytes(bytes + rec2), ParseError);
}

TEST(Journal, ResumeAfterATornTailContinuesTheRecording) {
  TempDir dir;
  std::mt19937_64 rng(5);
  const auto first = randomRecords(rng, 20);
  const auto second = randomRecords(rng, 10);
  {
    auto w = JournalWriter::create(dir / "r.dqj", sampleMeta(), quietOptions());
    for (const auto& r : first) w.append(r);
    w.flush();
    fs::copy_file(dir / "r.dqj", dir / "crashed.dqj");
  }
  // Tear the final record.
  fs::resize_file(dir / "crashed.dqj", fs::file_size(dir / "crashed.dqj") - 5);
  ASSERT_EQ(replayJournal(dir / "crashed.dqj").tail, JournalTail::kTorn);
  {
    auto w = JournalWriter::resume(dir / "crashed.dqj");
    for (const auto& r : second) w.append(r);
    w.close();
  }
  auto rep = replayJournal(dir / "crashed.dqj");
  EXPECT_EQ(rep.tail, JournalTail::kClosed);
  ASSERT_EQ(rep.records.size(), first.size() - 1 + second.size());
  for (std::size_t i = 0; i + 1 < first.size(); ++i) EXPECT_TRUE(sameRecord(rep.records[i], first[i]));
  for (std::size_t i = 0; i < second.size(); ++i) EXPECT_TRUE(sameRecord(rep.records[first.size() - 1 + i], second[i]));
  // Resuming a cleanly closed journal drops its End mark, so nothing follows an End record.
  {
    auto w = JournalWriter::resume(dir / "crashed.dqj");
    w.append(JournalEvent{9.0, "resumed"});
  }
  rep = replayJournal(dir / "crashed.dqj");
  EXPECT_EQ(rep.tail, JournalTail::kClosed);
  EXPECT_EQ(rep.events().back().text, "resumed");
  EXPECT_EQ(rep.records.size(), first.size() + second.size());
  EXPECT_THROW(JournalWriter::resume(dir / "nothing.dqj"), ParseError);
}

TEST(Journal, RefusesNonFiniteValuesUnknownStreamsAndOverwrites) {
  TempDir dir;
  auto w = JournalWriter::create(dir / "n.dqj", sampleMeta(), quietOptions());
  capture::LandmarkFrame f;
  f.pose.emplace();
  (*f.pose)[3].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.append(f), std::invalid_argument);
  JournalPose p{0, 0.0, 0, DualQuaternion{}};
  p.t = std::numeric_limits<double>::infinity();
  EXPECT_THROW(w.append(p), std::invalid_argument);
  p.t = 0;
  p.stream = 2;  // the meta names two streams
  EXPECT_THROW(w.append(p), std::invalid_argument);
  p.stream = 1;
  EXPECT_NO_THROW(w.append(p));
  w.close();
  EXPECT_THROW(w.append(p), std::logic_error);
  const auto rep = replayJournal(dir / "n.dqj");
  EXPECT_EQ(rep.records.size(), 1u);  // the refused records left nothing behind
  EXPECT_THROW(JournalWriter::create(dir / "n.dqj", sampleMeta()), std::system_error);
  JournalOptions o;
  o.overwrite = true;
  auto w2 = JournalWriter::create(dir / "n.dqj", sampleMeta(), o);
  w2.close();
  EXPECT_EQ(replayJournal(dir / "n.dqj").records.size(), 0u);
}

TEST(Journal, BackgroundFlushWritesIdleRecordsWithinTheInterval) {
  TempDir dir;
  JournalOptions o;
  o.flush_interval = std::chrono::milliseconds(50);
  o.sync_interval = std::chrono::milliseconds(100);
  auto w = JournalWriter::create(dir / "b.dqj", sampleMeta(), o);
  const auto before = fs::file_size(dir / "b.dqj");
  w.append(JournalEvent{0.5, "one idle record"});
  // Nothing else is appended: only the background thread can write it. Poll generously (a loaded
  // 2-core CI machine), but the record must arrive without flush() being called.
  const auto start = std::chrono::steady_clock::now();
  while (fs::file_size(dir / "b.dqj") == before && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GT(fs::file_size(dir / "b.dqj"), before);
  fs::copy_file(dir / "b.dqj", dir / "b2.dqj");
  const auto rep = replayJournal(dir / "b2.dqj");
  EXPECT_EQ(rep.tail, JournalTail::kOpen);
  ASSERT_EQ(rep.events().size(), 1u);
  EXPECT_EQ(rep.events()[0].text, "one idle record");
}

TEST(Journal, ConcurrentAppendsAreAllKeptWhole) {
  TempDir dir;
  JournalOptions o;
  o.flush_interval = std::chrono::milliseconds(1);
  auto w = JournalWriter::create(dir / "mt.dqj", sampleMeta(), o);
  std::vector<std::thread> threads;
  for (std::uint32_t s = 0; s < 2; ++s)
    threads.emplace_back([&w, s] {
      std::mt19937_64 rng(s);
      for (int k = 0; k < 500; ++k) w.append(JournalPose{s, k / 60.0, k, test::randomPose(rng)});
    });
  for (auto& t : threads) t.join();
  w.close();
  const auto rep = replayJournal(dir / "mt.dqj");
  for (std::uint32_t s = 0; s < 2; ++s) {
    const auto poses = rep.poses(s);
    ASSERT_EQ(poses.size(), 500u);
    for (int k = 0; k < 500; ++k) EXPECT_EQ(poses[static_cast<std::size_t>(k)].frame, k);  // in order per thread
  }
}

TEST(Journal, WorldLandmarksSurviveSoARecoveredCaptureIsPlacedInCAgain) {
  // issue 12 item 5: the studio journals every recorded landmark frame and recovers a crash by
  // pushing the journaled frames through a recorder with the journaled settings. Without the world
  // landmarks that recorder could not place anything in C (every frame kMissingDepth); with them
  // the recovered capture's poses are bit-identical to the uninterrupted recording's.
  const auto frames = readLandmarksJsonl(std::string(DQM_DATA_DIR) + "/landmarks/arm_raise.jsonl");
  ASSERT_FALSE(frames.empty());
  ASSERT_TRUE(frames.front().pose_world && frames.front().right_hand_world);
  TempDir dir;
  {
    auto w = JournalWriter::create(dir / "rec.dqj", sampleMeta(), quietOptions());
    for (const auto& f : frames) w.append(f);
    w.sync();  // what a crash after the last frame leaves (the replay needs no End record)
  }
  const JournalReplay rep = replayJournal(dir / "rec.dqj");
  const auto back = rep.frames();
  ASSERT_EQ(back.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) ASSERT_TRUE(sameFrame(frames[i], back[i])) << i;
  capture::RecorderOptions o;
  o.mode = capture::CaptureMode::limbs({capture::Limb::kRightUpperArm, capture::Limb::kRightLowerArm},
                                       capture::Space::kSpatial, true);
  o.frame = capture::PoseFrame::kCamera;
  o.camera = capture::intrinsicsFromFov(frames.front().width, frames.front().height);
  o.keys = capture::KeyPositionOptions::metricDefaults();
  for (const auto& mode : {o.mode, capture::CaptureMode::hand(capture::Hand::kRight, capture::Space::kSpatial, true)}) {
    o.mode = mode;
    const capture::Capture a = capture::captureSequence(frames, o), b = capture::captureSequence(back, o);
    ASSERT_EQ(a.tracks.size(), b.tracks.size());
    for (std::size_t t = 0; t < a.tracks.size(); ++t) {
      EXPECT_EQ(a.tracks[t].poses.size(), frames.size());  // every frame placed in C
      EXPECT_TRUE(b.tracks[t].marked.empty());
      ASSERT_EQ(a.tracks[t].poses.size(), b.tracks[t].poses.size());
      for (std::size_t k = 0; k < a.tracks[t].poses.size(); ++k)
        EXPECT_EQ(a.tracks[t].poses[k].pose.array(), b.tracks[t].poses[k].pose.array()) << t << " " << k;
      ASSERT_EQ(a.tracks[t].key_positions.size(), b.tracks[t].key_positions.size());
      for (std::size_t k = 0; k < a.tracks[t].key_positions.size(); ++k)
        EXPECT_EQ(a.tracks[t].key_positions[k].pose.array(), b.tracks[t].key_positions[k].pose.array());
    }
  }
  // and a frame without world landmarks reads back without them (the layout of older journals)
  capture::LandmarkFrame old = frames.front();
  old.pose_world.reset();
  old.right_hand_world.reset();
  {
    auto w = JournalWriter::create(dir / "old.dqj", sampleMeta(), quietOptions());
    w.append(old);
    w.close();
  }
  const auto o2 = replayJournal(dir / "old.dqj").frames();
  ASSERT_EQ(o2.size(), 1u);
  EXPECT_TRUE(sameFrame(old, o2[0]));
  EXPECT_FALSE(o2[0].pose_world.has_value());
}
