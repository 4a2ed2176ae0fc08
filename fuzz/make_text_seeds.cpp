// Writes seed inputs for the text-format fuzz targets with the project's own writers, from the
// synthetic capture (tests/reliability/synthetic.hpp) and the paper's Table 3.1:
//   make_text_seeds <root>  ->  <root>/landmarks_jsonl/, <root>/session/, <root>/trc/, <root>/pose_csv/
// (run by scripts/fuzz, so the seeds always match the current writers).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/pose_csv.hpp"
#include "dqm/io/session.hpp"
#include "dqm/io/trc.hpp"
#include "reliability/synthetic.hpp"

namespace fs = std::filesystem;

namespace {
void put(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 1;
  const fs::path root = argv[1];
  std::vector<dqm::capture::LandmarkFrame> frames;
  for (int k = 0; k < 3; ++k) frames.push_back(dqm::test::syntheticFrame(k * 20));
  frames[1].left_hand = frames[1].right_hand;
  frames[2].pose.reset();

  // Landmark JSON Lines.
  std::string jsonl;
  for (const auto& f : frames) jsonl += dqm::io::formatLandmarkLine(f) + "\n";
  put(root / "landmarks_jsonl" / "synthetic.jsonl", jsonl);
  put(root / "landmarks_jsonl" / "one_crlf.jsonl", dqm::io::formatLandmarkLine(frames[0]) + "\r\n");

  // A session: embedded frames, a capture from Table 3.1 (planar hand key positions), a motion.
  const double table31[][8] = {{0, 0, 0.402379, 0.915473, 0.237071, 0.282481, 0, 0},
                               {0, 0, 0.349517, 0.936929, 0.204133, 0.246651, 0, 0},
                               {0, 0, 0.228704, 0.973495, 0.156804, 0.191990, 0, 0}};
  dqm::io::Session s;
  s.source = {"synthetic", 60, 640, 480};
  s.landmarks = {frames[0], frames[1]};
  dqm::io::SessionCapture c;
  c.name = "right-hand";
  c.part = "right-hand";
  c.kind = dqm::capture::PartKind::kHand;
  c.space = dqm::capture::Space::kPlanar;
  c.mode = "key-positions";
  c.fps = 60;
  c.metadata["from"] = "table_3_1_planar";
  for (int i = 0; i < 3; ++i) {
    const dqm::DualQuaternion q = dqm::DualQuaternion::fromArray(table31[i]);
    c.samples.push_back({i / 60.0, i, "ok", q});
    c.key_positions.push_back({i / 60.0, i, q});
  }
  c.samples.push_back({3 / 60.0, 3, "no-hand", std::nullopt});
  s.captures.push_back(c);
  dqm::io::MotionDefinition m;
  m.name = "interp";
  m.capture = "right-hand";
  m.spec.method = dqm::motion::Method::kInterpolate;
  m.spec.degree = 2;
  m.spec.param = dqm::motion::Parametrization::kChord;
  s.motions.push_back(m);
  try {
    put(root / "session" / "session.json", dqm::io::formatSession(s, true));
  } catch (const std::exception& e) {
    // A status word or method this version does not know: write the simplest session instead.
    s.captures[0].samples.pop_back();
    put(root / "session" / "session.json", dqm::io::formatSession(s, true));
  }
  dqm::io::Session empty;
  put(root / "session" / "empty.json", dqm::io::formatSession(empty, false));

  // TRC: three joints over three frames, one frame missing a marker.
  dqm::io::TrcTrajectories t;
  t.markers = {"RWrist", "RElbow", "RShoulder"};
  for (int k = 0; k < 3; ++k) {
    t.times.push_back(k / 60.0);
    const auto& f = frames[0];
    std::vector<std::optional<dqm::Vec3>> row;
    for (int idx : {16, 14, 12}) {
      const auto& l = (*f.pose)[static_cast<std::size_t>(idx)];
      row.push_back(dqm::capture::toWorld(l.x, l.y, l.z + 0.01 * k, f.width, f.height));
    }
    t.positions.push_back(row);
  }
  t.data_rate = 60;
  put(root / "trc" / "joints_mm.trc", dqm::io::formatTrc(t));
  dqm::io::TrcWriteOptions o;
  o.units = dqm::io::TrcUnits::kPixels;
  o.axes = dqm::io::TrcAxes::kOpenSim;
  put(root / "trc" / "joints_px_opensim.trc", dqm::io::formatTrc(t, o));

  // Pose CSV: Table 3.1's key positions in every column set, and a capture with a gap.
  dqm::io::PoseTable pt;
  pt.metadata.set("kind", "key positions");
  pt.metadata.set("source", "table_3_1_planar");
  pt.has_label = true;
  for (int i = 0; i < 3; ++i) {
    dqm::io::PoseRow r;
    r.label = "C" + std::to_string(i + 1);
    r.pose = dqm::DualQuaternion::fromArray(table31[i]);
    pt.rows.push_back(r);
  }
  for (auto cols : {dqm::io::PoseColumns::kDualQuat, dqm::io::PoseColumns::kQuat, dqm::io::PoseColumns::kEuler,
                    dqm::io::PoseColumns::kMatrix})
    put(root / "pose_csv" / (std::string("keys_") + dqm::io::toString(cols) + ".csv"),
        dqm::io::formatPoseCsv(pt, cols));
  dqm::io::PoseTable cap;
  cap.metadata.set("kind", "captured");
  cap.lead = dqm::io::LeadColumns::kCapture;
  for (int i = 0; i < 3; ++i) {
    dqm::io::PoseRow r;
    r.t = i / 60.0;
    r.frame = i;
    if (i != 1) r.pose = dqm::DualQuaternion::fromArray(table31[i]);
    cap.rows.push_back(r);
  }
  put(root / "pose_csv" / "capture_gap.csv", dqm::io::formatPoseCsv(cap, dqm::io::PoseColumns::kQuat));
  return 0;
}
