// Uses the installed libraries: reads a paper table (io), turns it into tracks, writes and reads
// back its glTF scene (io's tinygltf, a private dependency of the static library) and measures
// the pose distance of the first two key positions (geometry; math (3.7)).
// Prints "rows N gltf-nodes M distance D".
#include <cstdio>
#include <exception>

#include "dqm/geometry/pose_distance.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/gltf.hpp"
#include "dqm/io/paper_tables.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer TABLE.csv\n");
    return 2;
  }
  try {
    const dqm::io::PaperTable table = dqm::io::readPaperTable(argv[1]);
    const auto poses = table.poses();
    const dqm::io::TrackSet set = dqm::io::tracksFromPaperTable(table);
    const dqm::io::GltfDocument doc = dqm::io::parseGltf(dqm::io::formatGltf(set), "consumer.glb");
    const double d =
        poses.size() > 1 ? dqm::poseDistance(poses[0], poses[1], dqm::kSeedDistanceRadius) : 0.0;
    std::printf("rows %zu gltf-nodes %zu distance %.6f\n", table.rows.size(), doc.nodes.size(), d);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
