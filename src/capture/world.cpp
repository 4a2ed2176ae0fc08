// design §3: MediaPipe normalised landmarks -> W.
#include "dqm/capture/world.hpp"

namespace dqm::capture {

namespace {
WorldHand handToWorld(const HandLandmarks& h, const std::optional<PoseLandmarks>& pose,
                      int wrist_index, int w, int hgt) {
  WorldHand out;
  // design §3: hand z is relative to the hand's wrist; add the pose wrist's z (relative to the hips).
  const double z0 = pose ? (*pose)[static_cast<std::size_t>(wrist_index)].z : 0.0;
  out.depth_from_pose = pose.has_value();
  for (std::size_t i = 0; i < h.size(); ++i) out.p[i] = toWorld(h[i].x, h[i].y, h[i].z + z0, w, hgt);
  return out;
}
}  // namespace

WorldFrame toWorld(const LandmarkFrame& f) {
  WorldFrame out;
  out.t = f.t;
  out.frame = f.frame;
  out.width = f.width;
  out.height = f.height;
  if (f.pose) {
    WorldPose p;
    for (std::size_t i = 0; i < f.pose->size(); ++i) {
      const PoseLandmark& l = (*f.pose)[i];
      p.p[i] = toWorld(l.x, l.y, l.z, f.width, f.height);
      p.visibility[i] = l.visibility;
    }
    out.pose = p;
  }
  if (f.left_hand) out.left_hand = handToWorld(*f.left_hand, f.pose, pose::kLeftWrist, f.width, f.height);
  if (f.right_hand)
    out.right_hand = handToWorld(*f.right_hand, f.pose, pose::kRightWrist, f.width, f.height);
  return out;
}

}  // namespace dqm::capture
