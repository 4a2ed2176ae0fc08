// End-to-end tracking speed (design §6): decoded 640×480 frames → smoothed pose + both hands, model
// complexity 1, the pipelined tracker (pose and hands on two threads, one XNNPACK thread each).
// Frames: Debian's opencv-doc sample video vtest.avi (people walking, too small for the detector)
// and the moving messi5.jpg sequence, 640×480, decoded before timing. Prints wall fps, the rate the
// CPU time allows on two idle cores, and per-model CPU milliseconds.
//
//   driver_track [--frames N] [--complexity C] [--video PATH] [--models DIR]
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dqm/vision/holistic.hpp"
#include "vision/reference_frames.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Run {
  double fps = 0;
  dqm::vision::TrackerStats stats;
};

Run runOnce(const std::vector<cv::Mat>& frames, const dqm::vision::TrackerOptions& opt, bool pipelined) {
  dqm::vision::HolisticTracker tracker(opt);
  long out = 0;
  const auto t0 = Clock::now();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double t = std::round(static_cast<double>(k) * 1000.0 / 30.0) / 1000.0;
    if (pipelined) {
      if (tracker.push(frames[k], t, static_cast<std::int64_t>(k))) ++out;
    } else {
      (void)tracker.track(frames[k], t, static_cast<std::int64_t>(k));
      ++out;
    }
  }
  if (pipelined && tracker.finish()) ++out;
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (out != static_cast<long>(frames.size())) std::fprintf(stderr, "driver_track: lost frames\n");
  return {static_cast<double>(frames.size()) / s, tracker.stats()};
}

void print(const char* label, const Run& r, bool pipelined) {
  const auto& s = r.stats;
  auto per = [](double ms, long n) { return n ? ms / static_cast<double>(n) : 0.0; };
  // CPU time per frame of each half; with the halves on two otherwise idle cores the frame rate is
  // bounded by the slower half (pipelined) or by their sum (synchronous).
  const double pose = per(s.cpu_pose_stage, s.frames), hands = per(s.cpu_hand_stage, s.frames);
  const double bound = 1000.0 / (pipelined ? std::max(pose, hands) : pose + hands);
  std::printf("%-32s wall %6.1f fps | CPU-bound %6.1f fps (pose half %.2f ms, hands half %.2f ms per frame)\n"
              "%-32s pose found %ld/%ld, detection ran %ld, hands found %ld | CPU ms per call: pose_detection %.2f, "
              "pose_landmark %.2f, hand_recrop %.2f, hand_landmark %.2f\n",
              label, r.fps, bound, pose, hands, "", s.pose_found, s.frames, s.detections_run, s.hands_found,
              per(s.ms_detection, s.detections_run), per(s.ms_pose, s.frames), per(s.ms_recrop, s.n_recrop),
              per(s.ms_hand, s.n_hand));
}

}  // namespace

int main(int argc, char** argv) {
  int n = 300, complexity = 1;
  std::string video = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
  std::string models;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--frames") n = std::atoi(argv[i + 1]);
    else if (a == "--complexity") complexity = std::atoi(argv[i + 1]);
    else if (a == "--video") video = argv[i + 1];
    else if (a == "--models") models = argv[i + 1];
  }
  try {
    std::vector<cv::Mat> seq;
    cv::VideoCapture cap(video);
    cv::Mat f;
    while (static_cast<int>(seq.size()) < n && cap.read(f)) {
      cv::Mat g;
      cv::resize(f, g, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
      seq.push_back(g);
    }
    if (seq.empty()) {
      std::fprintf(stderr, "driver_track: cannot read %s\n", video.c_str());
      return 2;
    }
    // One large person moving in the frame (messi5.jpg, tests/vision/reference_frames.hpp): the
    // case the bar is about (pose + both hands every frame).
    const std::vector<cv::Mat> moving = dqm::vision::testing::messiSequence(static_cast<int>(seq.size())).frames;
    dqm::vision::TrackerOptions opt;
    opt.complexity = complexity;
    opt.models = models;
    std::printf("driver_track: %zu frames 640x480, complexity %d, smoothing on, both hands\n", seq.size(), complexity);
    print("vtest.avi pipelined (2 threads)", runOnce(seq, opt, true), true);
    print("vtest.avi synchronous (1 thread)", runOnce(seq, opt, false), false);
    print("messi5 motion pipelined", runOnce(moving, opt, true), true);
    print("messi5 motion synchronous", runOnce(moving, opt, false), false);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "driver_track: %s\n", e.what());
    return 3;
  }
  return 0;
}
