// dqm_bvh_joints FILE.bvh LANDMARKS: dqmotion's own joint positions for the Blender test
// (tests/apps/bvh.cmake). Reads FILE.bvh with dqmotion's BVH reader, runs its forward kinematics
// (io/bvh.hpp) and prints, per frame and joint,
//   frame joint x y z cx cy cz bound
// x y z: the joint by forward kinematics (file axes, metres); cx cy cz: where LANDMARKS (read as
// `dqmotion export` reads them: the metric camera frame C) put that joint in that captured frame;
// bound: the most the two may differ, the sum over the bones from the root to the joint of
// |median length - that frame's length| (each bone's direction is the captured one, io/bvh.hpp,
// so the position error is a sum of (L_median - L_frame) times unit vectors). Frames without a
// body (held) print "nan" for the capture. Exit 2 on a bad file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>

#include "dqm/io/bvh.hpp"
#include "dqm/io/convert.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: dqm_bvh_joints FILE.bvh LANDMARKS\n";
    return 1;
  }
  try {
    const dqm::io::Bvh bvh = dqm::io::readBvh(argv[1]);
    const dqm::io::TrackSet set = dqm::io::captureTracks(dqm::io::readTracks(argv[2]));
    if (!set.body_landmarks)
      throw std::invalid_argument("no body landmarks in " + std::string(argv[2]));
    const auto& tab = *set.body_landmarks;
    const dqm::io::BodyBvh ref = dqm::io::bodyBvh(tab.t, tab.points);
    if (ref.bvh.frames.size() != bvh.frames.size() || ref.bvh.joints.size() != bvh.joints.size())
      throw std::invalid_argument(
          "the BVH does not match the skeleton dqmotion builds from the landmarks");
    for (std::size_t f = 0; f < bvh.frames.size(); ++f) {
      const dqm::io::BvhPose p = dqm::io::bvhForwardKinematics(bvh, f);
      const std::size_t k = ref.first_frame + f;
      const bool held = std::find(ref.held.begin(), ref.held.end(), k) != ref.held.end();
      const auto want = held ? std::nullopt : dqm::io::bodyJointTargets(tab.points[k]);
      for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
        double bound = 0;
        if (want)
          for (auto c = static_cast<int>(j); bvh.joints[static_cast<std::size_t>(c)].parent >= 0;
               c = bvh.joints[static_cast<std::size_t>(c)].parent) {
            const auto cu = static_cast<std::size_t>(c),
                       pu = static_cast<std::size_t>(bvh.joints[cu].parent);
            bound += std::abs(bvh.joints[cu].offset.norm() - ((*want)[cu] - (*want)[pu]).norm());
          }
        std::printf("%zu %s %.9f %.9f %.9f", f, bvh.joints[j].name.c_str(), p.position[j].x(),
                    p.position[j].y(), p.position[j].z());
        if (want)
          std::printf(" %.9f %.9f %.9f %.9f\n", (*want)[j].x(), (*want)[j].y(), (*want)[j].z(),
                      bound);
        else
          std::printf(" nan nan nan nan\n");
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "dqm_bvh_joints: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
