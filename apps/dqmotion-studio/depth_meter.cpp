// dqmotion-studio: the live depth readout (depth_meter.hpp).
#include "depth_meter.hpp"

#include <cmath>
#include <exception>
#include <sstream>

#include "dqm/capture/body_pose.hpp"
#include "dqm/geometry/dual_quaternion.hpp"

namespace dqm::studio {

using capture::BodyPart;
using capture::FrameStatus;
using capture::PartKind;

void DepthMeter::reset() {
  framer_.reset();
  depth_.clear();
  history_.clear();
  parts_.clear();
}

void DepthMeter::update(const capture::LandmarkFrame& f, const std::vector<BodyPart>& parts,
                        const Intrinsics& intrinsics) {
  if (parts != parts_) {
    parts_ = parts;
    history_.assign(parts.size(), {});
  }
  depth_.assign(parts.size(), {});
  for (std::size_t i = 0; i < parts.size(); ++i) depth_[i].part = parts[i];
  if (parts.empty() || f.width <= 0 || f.height <= 0) return;
  std::string problem;
  std::optional<capture::CameraFrameResult> placed;
  if (!f.pose_world && !f.left_hand_world && !f.right_hand_world) {
    problem = f.pose || f.left_hand || f.right_hand ? "no world landmarks in this frame"
                                                    : "nobody tracked";
  } else {
    try {
      if (!framer_) framer_.emplace(intrinsics(f.width, f.height));
      placed = framer_->place(f);
    } catch (const std::exception& e) {
      framer_.reset();
      problem = e.what();
    }
  }
  capture::PoseOptions po;
  po.min_length = 1e-4;  // metres in C, as the recorder
  for (std::size_t i = 0; i < parts.size(); ++i) {
    DepthReadout& d = depth_[i];
    auto& h = history_[i];
    if (!h.empty() && f.t < h.back().first) h.clear();  // rewound or looped: a new second
    if (placed) {
      const FrameStatus st =
          parts[i].kind == PartKind::kHand ? placed->hand(parts[i].hand()) : placed->body;
      if (st != FrameStatus::kOk) {
        d.problem = std::string(capture::toString(st));
      } else {
        const capture::PoseResult pr =
            capture::partPose(placed->frame, parts[i], capture::Space::kSpatial, po);
        if (pr.ok()) {
          const double z = -rigidFromDualQuat(*pr.pose).d.z();
          if (std::isfinite(z)) {
            d.depth = z;
            h.emplace_back(f.t, z);
          }
        } else {
          d.problem = std::string(capture::toString(pr.status));
        }
      }
    } else {
      d.problem = problem;
    }
    while (!h.empty() && h.front().first < f.t - 1.0) h.pop_front();
    d.samples = h.size();
    if (h.size() >= 3) {
      double mean = 0;
      for (const auto& s : h) mean += s.second;
      mean /= static_cast<double>(h.size());
      double ss = 0;
      for (const auto& s : h) ss += (s.second - mean) * (s.second - mean);
      d.noise = std::sqrt(ss / static_cast<double>(h.size() - 1));
    }
  }
}

std::string DepthMeter::line() const {
  std::ostringstream s;
  for (std::size_t i = 0; i < depth_.size(); ++i) {
    const auto& d = depth_[i];
    s << (i ? "; " : "") << "depth " << capture::name(d.part);
    if (d.depth) {
      s.setf(std::ios::fixed);
      s.precision(3);
      s << " " << *d.depth << " m";
    } else {
      s << ": " << (d.problem.empty() ? "not seen" : d.problem);
    }
    if (d.noise) {
      s.setf(std::ios::fixed);
      s.precision(4);
      s << " (noise " << *d.noise << " m over 1 s)";
    }
  }
  return s.str();
}

}  // namespace dqm::studio
