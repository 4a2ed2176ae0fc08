// The Holistic pipeline (design §5). Parameters from MediaPipe's public graph configs:
//   pose_detection_cpu.pbtxt        224×224 letterbox, [-1,1], SSD anchors (5 layers, strides
//                                   8,16,32,32,32), 12 coords, 4 keypoints, sigmoid, clip 100,
//                                   min score 0.5, weighted NMS IoU 0.3
//   pose_detection_to_roi.pbtxt     keypoints 0 → 1, 90°, scale 1.25, square_long
//   pose_landmark_by_roi_cpu.pbtxt  256×256, [0,1]; 39 landmarks, visibility/presence sigmoid,
//                                   heatmap refinement (kernel 7), pose flag ≥ 0.5
//   pose_landmarks_to_roi.pbtxt     auxiliary landmarks 33 → 34, 90°, scale 1.25, square_long
//   pose_landmark_filtering.pbtxt   visibility low-pass α 0.1; one-euro (min_cutoff, beta,
//                                   derivate_cutoff) = (0.05, 80, 1) for the landmarks and
//                                   (0.01, 10, 1) for the auxiliary ones: the values of the 2021
//                                   config, which the npm build reproduces (measured against it:
//                                   pose error 0.47 % vs 0.73 % with the current repository's
//                                   (0.1, 40, 1) / (0.01, 1, 1))
//   hand_landmarks_left_and_right_cpu.pbtxt  left = pose 15/17/19, right = 16/18/20
//   hand_visibility_from_hand_landmarks_from_pose.pbtxt  wrist visibility ≥ 0.1
//   hand_landmarks_from_pose_to_recrop_roi.pbtxt  scale 2.7, shift_y −0.1, square_long
//   hand_recrop_by_roi_cpu.pbtxt    256×256, [0,1], 2 points, −90°, shift_y −0.1, square_long
//   hand_tracking.pbtxt             previous-frame ROI (hand_landmarks_to_roi: scale 2, shift_y
//                                   −0.1) kept unless RoiTracking's requirements fail
//   hand_landmark_cpu.pbtxt         224×224, [0,1], hand flag ≥ 0.5, normalize_z 0.4; world
//                                   landmarks (output 3, 21×3 m) rotated by the hand ROI
//   tensors_to_pose_landmarks_and_segmentation.pbtxt, pose_landmarks_and_segmentation_inverse_
//   projection.pbtxt                world landmarks: output 4, 39×3 m, the first 33 kept, rotated
//                                   by the pose ROI (WorldLandmarkProjectionCalculator)
//   pose_landmark_filtering.pbtxt   world landmarks: one-euro (0.1, 40, 1), disable_value_scaling
//                                   (the only world filter MediaPipe has published; the npm
//                                   build's own cannot be read from holistic.binarypb)
#include "dqm/vision/holistic.hpp"

#include <chrono>
#include <ctime>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <numbers>
#include <span>
#include <stdexcept>
#include <thread>

#include "dqm/vision/filters.hpp"
#include "dqm/vision/image_tensor.hpp"
#include "dqm/vision/models.hpp"
#include "dqm/vision/network.hpp"

namespace dqm::vision {

namespace {

constexpr float kDeg = std::numbers::pi_v<float> / 180.0f;
using Hand = std::array<NormLandmark, 21>;

float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

/// CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID): per-model timings that a busy
/// machine's time slicing does not inflate.
struct CpuClock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
  }
};
double msSince(double t0) { return CpuClock::now() - t0; }

std::int64_t toMicros(double t) { return std::llround(t * 1e6); }

std::vector<Point2> points(std::span<const NormLandmark> lms) {
  std::vector<Point2> p;
  for (const auto& m : lms) p.push_back({m.x, m.y});
  return p;
}

std::string shapeText(const std::vector<int>& s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? "," : "") + std::to_string(s[i]);
  return out + "]";
}

/// The tensor shapes each role expects (docs/tflite.md "Models"): a valid TFLite
/// file that is not the right model is refused here, naming the file, not at the first frame.
struct Expected {
  std::vector<int> input;
  std::vector<std::pair<int, std::vector<int>>> outputs;  // (output index, shape)
};

Network loadNetwork(const std::filesystem::path& dir, const std::string& file, std::vector<int> outputs,
                    const Expected& e) {
  const auto path = modelFile(dir, file);
  Model m = loadTfliteModel(path);
  const auto fail = [&](const std::string& what) {
    throw ModelError(path.string(), "unexpected " + what + " — is this really " + file + "? (re-run scripts/fetch-models)");
  };
  if (m.inputs.size() != 1 || m.tensor(m.inputs[0]).shape != e.input)
    fail("input shape " + (m.inputs.empty() ? std::string("(none)") : shapeText(m.tensor(m.inputs[0]).shape)) +
         ", expected " + shapeText(e.input));
  for (const auto& [i, shape] : e.outputs) {
    if (static_cast<std::size_t>(i) >= m.outputs.size()) fail("number of outputs " + std::to_string(m.outputs.size()));
    const auto& got = m.tensor(m.outputs[static_cast<std::size_t>(i)]).shape;
    if (got != shape) fail("output " + std::to_string(i) + " shape " + shapeText(got) + ", expected " + shapeText(shape));
  }
  return Network(m, std::move(outputs), 1);
}

const Expected kPoseDetection{{1, 224, 224, 3}, {{0, {1, 2254, 12}}, {1, {1, 2254, 1}}}};
const Expected kPoseLandmark{{1, 256, 256, 3}, {{0, {1, 195}}, {1, {1, 1}}, {3, {1, 64, 64, 39}}, {4, {1, 117}}}};
const Expected kHandRecrop{{1, 256, 256, 3}, {{0, {1, 1, 1, 4}}}};
const Expected kHandLandmark{{1, 224, 224, 3}, {{0, {1, 63}}, {1, {1, 1}}, {3, {1, 63}}}};

class PoseStage {
 public:
  PoseStage(const std::filesystem::path& dir, const TrackerOptions& o)
      : opt_(o),
        detector_(loadNetwork(dir, "pose_detection.tflite", {}, kPoseDetection)),
        landmarks_(loadNetwork(dir, poseLandmarkModelName(o.complexity), {0, 1, 3, 4}, kPoseLandmark)),
        anchors_(ssdAnchors({})) {}

  void reset() {
    prev_roi_.reset();
    vis_.reset();
    lm_.reset();
    aux_vis_.reset();
    aux_.reset();
    world_.reset();
  }

  PoseResult run(const cv::Mat& bgr, std::int64_t t_us, TrackerStats& st) {
    const double start = CpuClock::now();
    PoseResult r = runStage(bgr, t_us, st);
    st.cpu_pose_stage += msSince(start);
    return r;
  }

 private:
  PoseResult runStage(const cv::Mat& bgr, std::int64_t t_us, TrackerStats& st) {
    const int W = bgr.cols, H = bgr.rows;
    PoseResult res;
    NormRect roi;
    if (prev_roi_ && !opt_.static_image) {
      roi = *prev_roi_;
    } else {
      ++st.detections_run;
      const auto t0 = CpuClock::now();
      const Padding4 pad = imageToTensor(bgr, {0.5f, 0.5f, 1.0f, 1.0f, 0.0f}, 224, 224, true, Border::kZero, -1.0f,
                                         1.0f, detector_.input());
      detector_.run();
      auto dets = weightedNms(decodeDetections(detector_.output(0), detector_.output(1), anchors_, {}), 0.3f);
      st.ms_detection += msSince(t0);
      if (dets.empty()) return lost();
      const Detection d = removeLetterbox(dets.front(), pad);
      roi = transformRect(alignmentPointsRect(d.keypoints, 0, 1, 90 * kDeg, W, H), {1.25f, 1.25f, 0, 0, true}, W, H);
    }
    const auto t1 = CpuClock::now();
    const Padding4 pad = imageToTensor(bgr, roi, 256, 256, true, Border::kReplicate, 0.0f, 1.0f, landmarks_.input());
    landmarks_.run();
    const float flag = landmarks_.output(1)[0];
    if (flag < 0.5f) {
      st.ms_pose += msSince(t1);
      return lost();
    }
    std::array<NormLandmark, 39> all{};
    const auto raw = landmarks_.output(0);
    for (std::size_t i = 0; i < 39; ++i) {
      // TensorsToLandmarksCalculator: pixels of the 256×256 input → [0,1]; z on the scale of x.
      all[i] = {raw[5 * i] / 256.0f, raw[5 * i + 1] / 256.0f, raw[5 * i + 2] / 256.0f, sigmoid(raw[5 * i + 3]),
                sigmoid(raw[5 * i + 4])};
    }
    refineFromHeatmap(all, landmarks_.output(3), 64, 64, 39, 7);
    removeLetterbox(all, pad);
    projectLandmarks(all, roi);
    // World landmarks: metres about the hips' midpoint, only rotated (no letterbox, no scale).
    projectWorldLandmarks(landmarks_.output(4), roi.rotation, res.world);
    st.ms_pose += msSince(t1);

    std::copy(all.begin(), all.begin() + 33, res.landmarks.begin());
    std::array<NormLandmark, 2> aux{all[33], all[34]};
    if (opt_.smooth) {
      vis_.apply(res.landmarks);
      lm_.apply(res.landmarks, t_us, W, H);
      aux_vis_.apply(aux);
      aux_.apply(aux, t_us, W, H);
      world_.apply(res.world, t_us);
    }
    const auto kp = points(aux);
    prev_roi_ = transformRect(alignmentPointsRect(kp, 0, 1, 90 * kDeg, W, H), {1.25f, 1.25f, 0, 0, true}, W, H);
    res.found = true;
    res.roi = roi;
    return res;
  }

  PoseResult lost() {
    reset();
    return {};
  }

  TrackerOptions opt_;
  Network detector_, landmarks_;
  std::vector<Point2> anchors_;
  std::optional<NormRect> prev_roi_;
  VisibilitySmoother vis_{0.1}, aux_vis_{0.1};
  LandmarksSmoother lm_{{0.05, 80.0, 1.0}}, aux_{{0.01, 10.0, 1.0}};
  WorldLandmarksSmoother world_{{0.1, 40.0, 1.0}};
};

/// The hands' re-crop half: pose landmarks → hand ROI → hand_recrop → re-crop ROI. Runs on the
/// pose thread, so that the two threads of the pipeline carry similar loads.
class RecropStage {
 public:
  explicit RecropStage(const std::filesystem::path& dir) : recrop_(loadNetwork(dir, "hand_recrop.tflite", {}, kHandRecrop)) {}

  /// side 0 = left (pose 15, 17, 19), 1 = right (16, 18, 20); nullopt when the pose has no
  /// visible wrist on that side.
  std::optional<NormRect> run(const cv::Mat& bgr, const PoseResult& pose, int side, TrackerStats& st) {
    if (!pose.found) return std::nullopt;
    const int W = bgr.cols, H = bgr.rows;
    const auto& wrist = pose.landmarks[static_cast<std::size_t>(15 + side)];
    const auto& pinky = pose.landmarks[static_cast<std::size_t>(17 + side)];
    const auto& index = pose.landmarks[static_cast<std::size_t>(19 + side)];
    if (wrist.visibility < 0.1f) return std::nullopt;  // HandVisibilityFromHandLandmarksFromPose
    const NormRect fromPose = transformRect(handRectFromPose({wrist.x, wrist.y}, {pinky.x, pinky.y}, {index.x, index.y}, W, H),
                                            {2.7f, 2.7f, 0, -0.1f, true}, W, H);
    const auto t0 = CpuClock::now();
    const Padding4 pad = imageToTensor(bgr, fromPose, 256, 256, true, Border::kReplicate, 0.0f, 1.0f, recrop_.input());
    recrop_.run();
    const auto r = recrop_.output(0);
    std::array<NormLandmark, 2> two{NormLandmark{r[0] / 256.0f, r[1] / 256.0f, 0, 0, 0},
                                    NormLandmark{r[2] / 256.0f, r[3] / 256.0f, 0, 0, 0}};
    removeLetterbox(two, pad);
    projectLandmarks(two, fromPose);
    const auto kp = points(two);
    const NormRect recropRoi =
        transformRect(alignmentPointsRect(kp, 0, 1, -90 * kDeg, W, H), {1.0f, 1.0f, 0, -0.1f, true}, W, H);
    st.ms_recrop += msSince(t0);
    ++st.n_recrop;
    return recropRoi;
  }

 private:
  Network recrop_;
};

/// The hands' landmark half: tracking ROI (previous frame's hand or the re-crop), hand landmarks.
class HandStage {
 public:
  explicit HandStage(const std::filesystem::path& dir)
      : hand_(loadNetwork(dir, "hand_landmark_full.tflite", {0, 1, 3}, kHandLandmark)) {}

  void reset() { prev_[0].reset(), prev_[1].reset(); }

  std::optional<HandResult> run(const cv::Mat& bgr, const std::optional<NormRect>& recropRoi, int side,
                                TrackerStats& st) {
    auto& prev = prev_[side];
    if (!recropRoi) {
      prev.reset();
      return std::nullopt;
    }
    const int W = bgr.cols, H = bgr.rows;
    NormRect roi = *recropRoi;
    if (prev) {
      const NormRect prevRoi = transformRect(handLandmarksToRect(*prev, W, H), {2.0f, 2.0f, 0, -0.1f, true}, W, H);
      if (keepTracking(prevRoi, *prev, *recropRoi, W, H)) roi = prevRoi;
    }
    const auto t0 = CpuClock::now();
    const Padding4 pad = imageToTensor(bgr, roi, 224, 224, true, Border::kReplicate, 0.0f, 1.0f, hand_.input());
    hand_.run();
    st.ms_hand += msSince(t0);
    ++st.n_hand;
    if (hand_.output(1)[0] < 0.5f) {
      prev.reset();
      return std::nullopt;
    }
    HandResult r;
    Hand& h = r.landmarks;
    const auto raw = hand_.output(0);
    for (std::size_t i = 0; i < 21; ++i)
      h[i] = {raw[3 * i] / 224.0f, raw[3 * i + 1] / 224.0f, raw[3 * i + 2] / 224.0f / 0.4f, 0, 0};
    removeLetterbox(h, pad);
    projectLandmarks(h, roi);
    // hand_landmark_cpu.pbtxt: world landmarks (metres, origin near the hand's centre) rotated by
    // the ROI the hand was predicted in.
    projectWorldLandmarks(hand_.output(3), roi.rotation, r.world);
    prev = h;
    ++st.hands_found;
    return r;
  }

 private:
  Network hand_;
  std::optional<Hand> prev_[2];
};

struct Job {
  cv::Mat image;
  PoseResult pose;
  std::optional<NormRect> recrop[2];  // re-crop ROIs (left, right)
  double t = 0;
  std::int64_t frame = 0;
};

}  // namespace

void projectWorldLandmarks(std::span<const float> raw, float rotation, std::span<capture::WorldLandmark> out) {
  // WorldLandmarkProjectionCalculator::Process, in float as there.
  if (raw.size() < 3 * out.size()) throw std::invalid_argument("projectWorldLandmarks: too few values");
  const float c = std::cos(rotation), s = std::sin(rotation);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const float x = raw[3 * i], y = raw[3 * i + 1], z = raw[3 * i + 2];
    out[i] = {c * x - s * y, s * x + c * y, z};
  }
}

capture::LandmarkFrame toLandmarkFrame(const PoseResult& pose, const std::optional<HandResult>& left,
                                       const std::optional<HandResult>& right, double t, std::int64_t frame,
                                       int width, int height) {
  capture::LandmarkFrame f;
  f.t = t;
  f.frame = frame;
  f.width = width;
  f.height = height;
  if (pose.found) {
    capture::PoseLandmarks p;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto& m = pose.landmarks[i];
      p[i] = {m.x, m.y, m.z, m.visibility};
    }
    f.pose = p;
    f.pose_world = pose.world;
  }
  auto hand = [](const std::optional<HandResult>& h) -> std::optional<capture::HandLandmarks> {
    if (!h) return std::nullopt;
    capture::HandLandmarks out;
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {h->landmarks[i].x, h->landmarks[i].y, h->landmarks[i].z};
    return out;
  };
  auto world = [](const std::optional<HandResult>& h) -> std::optional<capture::WorldLandmarks21> {
    if (!h) return std::nullopt;
    return h->world;
  };
  f.left_hand = hand(left);
  f.right_hand = hand(right);
  f.left_hand_world = world(left);
  f.right_hand_world = world(right);
  return f;
}

struct HolisticTracker::Impl {
  TrackerOptions opt;
  PoseStage pose;
  std::optional<RecropStage> recrop;
  std::optional<HandStage> hands;
  TrackerStats stats;
  TrackerStats hand_stats;  // written by the hand thread only while a job runs

  // Hand worker (pipelined mode).
  std::thread worker;
  std::mutex mu;
  std::condition_variable cv;
  std::optional<Job> job;                          // waiting for the worker
  std::optional<capture::LandmarkFrame> done;      // finished by the worker
  bool busy = false, stop = false;
  std::exception_ptr error;

  Impl(const TrackerOptions& o, const std::filesystem::path& dir) : opt(o), pose(dir, o) {
    if (o.hands) {
      recrop.emplace(dir);
      hands.emplace(dir);
    }
  }

  capture::LandmarkFrame handsFor(const Job& j, TrackerStats& st) {
    std::optional<HandResult> left, right;
    const double start = CpuClock::now();
    if (hands) {
      left = hands->run(j.image, j.recrop[0], 0, st);
      right = hands->run(j.image, j.recrop[1], 1, st);
    }
    st.cpu_hand_stage += msSince(start);
    return toLandmarkFrame(j.pose, left, right, j.t, j.frame, j.image.cols, j.image.rows);
  }

  /// Pose landmarks and the hands' re-crop ROIs of one frame (the first thread's share).
  Job poseHalf(const cv::Mat& bgr, double t, std::int64_t frame) {
    Job j{bgr, pose.run(bgr, toMicros(t), stats), {}, t, frame};
    if (recrop) {
      const double start = CpuClock::now();
      for (int side = 0; side < 2; ++side) j.recrop[side] = recrop->run(bgr, j.pose, side, stats);
      stats.cpu_pose_stage += msSince(start);
    }
    ++stats.frames;
    if (j.pose.found) ++stats.pose_found;
    return j;
  }

  void startWorker() {
    if (worker.joinable()) return;
    worker = std::thread([this] {
      std::unique_lock lock(mu);
      for (;;) {
        cv.wait(lock, [this] { return stop || job.has_value(); });
        if (stop) return;
        Job j = std::move(*job);
        job.reset();
        lock.unlock();
        std::optional<capture::LandmarkFrame> out;
        std::exception_ptr err;
        try {
          out = handsFor(j, hand_stats);
        } catch (...) {
          err = std::current_exception();
        }
        lock.lock();
        done = std::move(out);
        error = err;
        busy = false;
        cv.notify_all();
      }
    });
  }

  std::optional<capture::LandmarkFrame> collect() {
    std::unique_lock lock(mu);
    cv.wait(lock, [this] { return !busy; });
    if (error) std::rethrow_exception(std::exchange(error, nullptr));
    mergeHandStats();
    return std::exchange(done, std::nullopt);
  }

  void mergeHandStats() {
    stats.ms_recrop += hand_stats.ms_recrop;
    stats.ms_hand += hand_stats.ms_hand;
    stats.n_recrop += hand_stats.n_recrop;
    stats.n_hand += hand_stats.n_hand;
    stats.hands_found += hand_stats.hands_found;
    stats.cpu_hand_stage += hand_stats.cpu_hand_stage;
    hand_stats = {};
  }

  ~Impl() {
    {
      std::lock_guard lock(mu);
      stop = true;
    }
    cv.notify_all();
    if (worker.joinable()) worker.join();
  }
};

HolisticTracker::HolisticTracker(const TrackerOptions& options) {
  (void)poseLandmarkModelName(options.complexity);  // validates the complexity first
  impl_ = std::make_unique<Impl>(options, modelDirectory(options.models));
}
HolisticTracker::~HolisticTracker() = default;

capture::LandmarkFrame HolisticTracker::track(const cv::Mat& bgr, double t, std::int64_t frame) {
  if (auto pending = finish(); pending) throw std::logic_error("track() called with a pipelined frame in flight");
  return impl_->handsFor(impl_->poseHalf(bgr, t, frame), impl_->stats);
}

std::optional<capture::LandmarkFrame> HolisticTracker::push(const cv::Mat& bgr, double t, std::int64_t frame) {
  impl_->startWorker();
  Job j = impl_->poseHalf(bgr, t, frame);  // overlaps the worker's hands of the previous frame
  auto previous = impl_->collect();
  {
    std::lock_guard lock(impl_->mu);
    impl_->job = std::move(j);
    impl_->busy = true;
  }
  impl_->cv.notify_all();
  return previous;
}

std::optional<capture::LandmarkFrame> HolisticTracker::finish() {
  if (!impl_->worker.joinable()) return std::nullopt;
  return impl_->collect();
}

void HolisticTracker::reset() {
  (void)finish();
  impl_->pose.reset();
  if (impl_->hands) impl_->hands->reset();
}

const TrackerStats& HolisticTracker::stats() const { return impl_->stats; }
const TrackerOptions& HolisticTracker::options() const { return impl_->opt; }

}  // namespace dqm::vision
