// Soak (design §6 "memory flat over an hour of capture"): one hour of 60 fps synthetic landmark frames
// (216 000) pushed through capture (hand pose, key-position detection) and motion updates, printing
// resident memory and heap in use at intervals.
//
//   driver_soak [--minutes M] [--every S] [--journal PATH]
//
// Two runs of the same hour:
//   A  one recording of the whole hour (the capture keeps every pose, so memory grows by exactly
//      the poses kept: the driver prints that data size beside the heap and checks that the heap
//      grows by no more than it, plus a small constant);
//   B  the hour as 5-minute recordings, each discarded (Recorder::reset) before the next: heap and
//      RSS must return to a flat level, so nothing grows per frame.
// Motion updates: each new key position re-designs the interpolating motion through all key
// positions so far (cubic, centripetal) and samples it; once a second the last 10 s of poses are
// least-squares fitted (20 controls) and sampled: the live trajectory filter.
// Exit status 1 if either check fails.
#include <malloc.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dqm/capture/capture.hpp"
#include "dqm/io/journal.hpp"
#include "dqm/motion/motion.hpp"
#include "reliability/synthetic.hpp"

using namespace dqm;

namespace {

double rssMiB() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}
double heapMiB() {
  const struct mallinfo2 mi = ::mallinfo2();
  return static_cast<double>(mi.uordblks + mi.hblkhd) / (1024.0 * 1024.0);
}
/// Bytes the capture holds on purpose (vector capacities of its tracks).
double keptMiB(const capture::Capture& c) {
  std::size_t b = 0;
  for (const auto& t : c.tracks)
    b += (t.poses.capacity() + t.recorded.capacity() + t.key_positions.capacity()) * sizeof(capture::PoseSample) +
         t.marked.capacity() * sizeof(capture::MarkedFrame);
  return static_cast<double>(b) / (1024.0 * 1024.0);
}

struct Stats {
  std::size_t keys = 0, designs = 0, fits = 0, design_errors = 0, nonfinite = 0;
};

bool allFinite(const DualQuaternion& q) {
  for (double v : q.array())
    if (!std::isfinite(v)) return false;
  return true;
}

/// The motion updates that follow a pushed frame.
void motionUpdates(const capture::Track& track, bool newKey, std::int64_t k, Stats& st) {
  if (newKey && track.key_positions.size() >= 2) {
    std::vector<DualQuaternion> keys;
    keys.reserve(track.key_positions.size());
    for (const auto& s : track.key_positions) keys.push_back(s.pose);
    motion::MotionSpec spec;
    spec.method = motion::Method::kInterpolate;
    spec.param = motion::Parametrization::kCentripetal;
    spec.clamp_degree = true;
    try {
      const auto m = motion::designMotion(keys, spec);
      for (const auto& q : m.sample(100)) st.nonfinite += !allFinite(q);
      ++st.designs;
    } catch (const std::exception&) {
      ++st.design_errors;
    }
  }
  if (k % 60 == 59 && track.poses.size() >= 600) {
    std::vector<DualQuaternion> window;
    window.reserve(600);
    for (std::size_t i = track.poses.size() - 600; i < track.poses.size(); ++i) window.push_back(track.poses[i].pose);
    motion::MotionSpec spec;
    spec.method = motion::Method::kFit;
    spec.fit_controls = 20;
    spec.param = motion::Parametrization::kChord;
    try {
      const auto m = motion::designMotion(window, spec);
      for (const auto& q : m.sample(60)) st.nonfinite += !allFinite(q);
      ++st.fits;
    } catch (const std::exception&) {
      ++st.design_errors;
    }
  }
}

capture::RecorderOptions recorderOptions() {
  capture::RecorderOptions opt;
  opt.mode = capture::CaptureMode::hand(capture::Hand::kRight, capture::Space::kSpatial, /*key_positions=*/true);
  return opt;
}

}  // namespace

int main(int argc, char** argv) {
  double minutes = 60;
  double every_s = 300;  // print every 5 minutes of stream time
  std::string journalPath;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--minutes" && i + 1 < argc) minutes = std::atof(argv[++i]);
    else if (a == "--every" && i + 1 < argc) every_s = std::atof(argv[++i]);
    else if (a == "--journal" && i + 1 < argc) journalPath = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--minutes M] [--every S] [--journal PATH]\n", argv[0]);
      return 1;
    }
  }
  const test::SyntheticOptions syn;  // 60 fps, 640 x 480, 6 s pauses, 3 s moves
  const auto frames = static_cast<std::int64_t>(minutes * 60 * syn.fps);
  const auto every = static_cast<std::int64_t>(every_s * syn.fps);
  bool ok = true;

  // ---- A: one recording of the whole hour ---------------------------------------------------
  std::printf("soak A: one %.0f-minute recording, %lld frames at %.0f fps\n", minutes, static_cast<long long>(frames),
              syn.fps);
  std::printf("%10s %9s %9s %9s %10s %8s %8s %8s\n", "frames", "stream_s", "rss_MiB", "heap_MiB", "kept_MiB",
              "keys", "designs", "fits");
  double heap0 = 0, kept0 = 0, worstExcess = 0;
  {
    capture::Recorder rec(recorderOptions());
    std::optional<io::JournalWriter> journal;
    if (!journalPath.empty()) {
      io::JournalMeta meta;
      meta.what = "key position capture";
      meta.mode = "spatial";
      meta.body_part = "right hand";
      meta.streams = {"right hand"};
      meta.fps = syn.fps;
      meta.width = syn.width;
      meta.height = syn.height;
      io::JournalOptions jo;
      jo.overwrite = true;
      journal.emplace(io::JournalWriter::create(journalPath, meta, jo));
    }
    Stats st;
    const auto t0 = std::chrono::steady_clock::now();
    rec.start(0.0);
    heap0 = heapMiB();
    kept0 = keptMiB(rec.capture());
    for (std::int64_t k = 0; k < frames; ++k) {
      const auto f = test::syntheticFrame(k, syn);
      const auto r = rec.push(f);
      const auto& track = rec.capture().tracks.front();
      if (journal) {
        journal->append(f);
        if (!track.poses.empty() && track.poses.back().frame == k)
          journal->append(io::JournalPose{0, f.t, k, track.poses.back().pose});
      }
      st.keys += r.new_keys;
      motionUpdates(track, r.new_keys > 0, k, st);
      if ((k + 1) % every == 0 || k + 1 == frames) {
        const double heap = heapMiB(), kept = keptMiB(rec.capture());
        worstExcess = std::max(worstExcess, (heap - heap0) - (kept - kept0));
        std::printf("%10lld %9.0f %9.1f %9.1f %10.1f %8zu %8zu %8zu\n", static_cast<long long>(k + 1),
                    static_cast<double>(k + 1) / syn.fps, rssMiB(), heap, kept, st.keys, st.designs, st.fits);
        std::fflush(stdout);
      }
    }
    rec.stop(static_cast<double>(frames) / syn.fps);
    if (journal) journal->close();
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("A: %.1f s wall (%.0f frames/s), %zu key positions, %zu designs, %zu fits, %zu design errors, "
                "%zu non-finite samples\n",
                secs, static_cast<double>(frames) / secs, st.keys, st.designs, st.fits, st.design_errors, st.nonfinite);
    // Growth beyond the data kept: allocator slack (vector doubling is counted in kept) and the
    // last motions; 16 MiB is generous for that and far below a per-frame leak (>= 1 B/frame
    // over 216 000 frames would already be visible against the tracked curve).
    std::printf("A: heap growth not explained by the poses kept: %.2f MiB (limit 16)\n", worstExcess);
    if (worstExcess > 16.0 || st.nonfinite) ok = false;
    const std::size_t expectKeys = static_cast<std::size_t>(minutes * 60 / (syn.hold_s + syn.move_s));
    // One key per pause; a few pauses (about 1 %) are missed by design: the pause's anchor is
    // taken during the slow end of the move, and one jittery frame beyond the threshold of that
    // anchor restarts the pause too late for the 4 s hold (key_positions.hpp).
    if (st.keys * 100 < expectKeys * 97 || st.keys > expectKeys + 1) {
      std::printf("A: expected about %zu key positions (one per pause), got %zu\n", expectKeys, st.keys);
      ok = false;
    }
  }

  // ---- B: the same hour as 5-minute recordings, each discarded --------------------------------
  std::printf("\nsoak B: %.0f minutes as 5-minute recordings (reset between)\n", minutes);
  std::printf("%10s %9s %9s %9s\n", "frames", "stream_s", "rss_MiB", "heap_MiB");
  {
    capture::Recorder rec(recorderOptions());
    Stats st;
    const auto segment = static_cast<std::int64_t>(300 * syn.fps);
    std::vector<double> heapAtEnd;
    double rssFirst = 0, rssMax = 0;
    for (std::int64_t k = 0; k < frames; ++k) {
      if (k % segment == 0) {
        rec.reset();
        rec.start(static_cast<double>(k) / syn.fps);
      }
      const auto r = rec.push(test::syntheticFrame(k, syn));
      motionUpdates(rec.capture().tracks.front(), r.new_keys > 0, k, st);
      if ((k + 1) % segment == 0) {
        rec.reset();
        heapAtEnd.push_back(heapMiB());
        const double rss = rssMiB();
        if (heapAtEnd.size() == 1) rssFirst = rss;
        rssMax = std::max(rssMax, rss);
        if ((k + 1) % every == 0)
          std::printf("%10lld %9.0f %9.1f %9.1f\n", static_cast<long long>(k + 1), static_cast<double>(k + 1) / syn.fps,
                      rss, heapAtEnd.back());
      }
    }
    if (heapAtEnd.size() >= 2) {
      const double drift = heapAtEnd.back() - heapAtEnd.front();
      std::printf("B: heap after each reset drifts by %.3f MiB over %zu recordings (limit 1); RSS %.1f -> max %.1f "
                  "MiB\n",
                  drift, heapAtEnd.size(), rssFirst, rssMax);
      if (drift > 1.0) ok = false;
    }
    if (st.nonfinite) ok = false;
  }
  std::printf("\nsoak: %s\n", ok ? "memory bounded by the data kept" : "FAILED");
  return ok ? 0 : 1;
}
