// dqmotion synthesize: planar and spherical four-bar linkages through key positions (issue 18;
// docs/synthesis.md). Reads any pose file dqmotion reads (or a session), keeps the key positions;
// planar keys (rotations about z, x-y translations) give planar four-bars of the asked dyad
// types, spatial keys spherical four-bars from their rotations (--kind forces either); every pair
// of dyads is ranked as a four-bar by its geometric error at the keys with its defects, and the
// linkage JSON is written atomically; optionally the coupler's motion (pose CSV), a drawing of
// the linkage at every key (.svg or .png) and a video of it moving (--animate, H.264 MP4).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

#include <spdlog/spdlog.h>

#include "command.hpp"
#include "dqm/io/atomic_file.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/input.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/pose_csv.hpp"
#include "dqm/synthesis/planar.hpp"
#include "dqm/synthesis/spherical.hpp"
#include "paths.hpp"
#include "synth_drawing.hpp"

#if DQM_HAVE_VIDEO
#include "dqm/render/video_writer.hpp"
#endif
#if DQM_HAVE_RENDER
#include <opencv2/imgcodecs.hpp>
#endif

namespace dqm::cli {

namespace {

using synthesis::Dyad;
using synthesis::DyadType;
using synthesis::Evaluation;
using synthesis::PlanarPose;
using synthesis::Vec2;

constexpr double kDeg = 180.0 / std::numbers::pi;

struct SynthArgs {
  std::string input, output, format = "auto", track, coupler_csv, drawing, animate;
  std::string kind = "auto";
  double max_arc_deg = 0;
  std::size_t animate_frames = 180;
  std::string dyads = "RR,PR,RP,PP";
  std::string region;
  std::size_t candidates = 10;
  std::size_t coupler_samples = 361;
  double max_length = 0;
  double min_transmission = 30;
  double max_link_ratio = 20;
  double planar_tolerance = 1e-6;
};

struct Keys {
  std::vector<DualQuaternion> poses;
  std::vector<std::string> labels;
  std::string units = "unknown", frame = "unknown", name;
  std::vector<std::string> notes;
};

Keys readKeys(const SynthArgs& a) {
  io::InputText text = io::readInput(a.input, io::formatFromName(a.format));
  Keys k;
  k.name = text.name;
  if (text.format == io::FileFormat::kPoseCsv || text.format == io::FileFormat::kPaperTable ||
      io::isPaperTableText(text.text)) {
    const io::PoseTable t = io::readPoseCsv(text);
    std::size_t gaps = 0;
    for (const auto& r : t.rows) {
      if (!r.pose) {
        ++gaps;
        continue;
      }
      k.poses.push_back(*r.pose);
      k.labels.push_back(r.label);
    }
    if (gaps) k.notes.push_back("skipped " + std::to_string(gaps) + " rows without a pose");
    if (const std::string* u = t.metadata.find("units")) k.units = *u;
    if (const std::string* f = t.metadata.find("frame")) k.frame = *f;
    // (a paper table is read into W px, its metadata says so: io/pose_csv.hpp)
    return k;
  }
  const io::TrackSet set = io::captureTracks(io::tracksFromInput(std::move(text)));
  const io::PoseTrack* pick = nullptr;
  std::string names;
  for (const auto& tr : set.tracks) {
    names += (names.empty() ? "" : ", ") + tr.name;
    if (!a.track.empty() ? tr.name == a.track : (tr.key_positions && !pick)) pick = &tr;
  }
  if (!pick && a.track.empty() && set.tracks.size() == 1) pick = &set.tracks.front();
  if (!pick)
    throw std::invalid_argument(k.name + ": " +
                                (a.track.empty()
                                     ? "no key-position track (choose one with --track: "
                                     : "no track named '" + a.track + "' (tracks: ") +
                                names + ")");
  for (std::size_t i = 0; i < pick->poses.size(); ++i)
    if (pick->poses[i]) {
      k.poses.push_back(*pick->poses[i]);
      k.labels.push_back("");
    }
  k.units = std::string(set.unit());
  k.frame = set.frame == capture::PoseFrame::kCamera ? "C (metric camera frame)"
                                                     : "W (image pixels, y up)";
  k.notes.push_back("key positions: track '" + pick->name + "'");
  for (const auto& n : set.notes) k.notes.push_back(n);
  return k;
}

std::string num(double v) {
  return std::isfinite(v) ? io::formatDouble(v) : "null";
}
std::string vec(const Vec2& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + "]";
}
std::string str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      o += '\\', o += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else
      o += c;
  }
  return o + "\"";
}
std::string boolean(bool b) {
  return b ? "true" : "false";
}
template <class F>
std::string list(std::size_t n, F f) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + f(i);
  return s + "]";
}

// The end of a synthesis JSON, the same for planar and spherical four-bars: whether one is
// recommended, the note when none is, the best linkage, the candidates and the dyads.
template <class Result, class Candidate, class CandidateJson, class DyadJson>
void writeLinkageTail(std::ostream& j, const Result& r, const Candidate* best, bool anyGood,
                      const char* noCandidate, std::size_t maxCandidates,
                      CandidateJson candidateJson, DyadJson dyadJson) {
  j << "  \"recommended\": " << boolean(anyGood) << ",\n";
  if (!best)
    j << "  \"note\": \"" << noCandidate << "\",\n";
  else if (!anyGood)
    j << "  \"note\": \"no candidate without defects: the linkage below is the best fit and is not "
         "recommended\",\n";
  j << "  \"linkage\": " << (best ? candidateJson(*best, 1, "  ") : "null") << ",\n";
  j << "  \"candidates_total\": " << r.candidates.size() << ",\n";
  j << "  \"excluded\": " << r.excluded << ",\n";
  const std::size_t nc = std::min(maxCandidates, r.candidates.size());
  j << "  \"candidates\": [";
  for (std::size_t i = 0; i < nc; ++i)
    j << (i ? ", " : "") << candidateJson(r.candidates[i], i + 1, "  ");
  j << "],\n";
  j << "  \"dyads\": " << list(r.dyads.size(), [&](std::size_t i) { return dyadJson(r.dyads[i]); })
    << "\n}\n";
}

std::string dyadJson(const Dyad& d) {
  std::string s = "{\"type\": " + str(synthesis::toString(d.type));
  switch (d.type) {
    case DyadType::kRR:
      s += ", \"fixed_pivot\": " + vec(d.fixed_pivot) +
           ", \"moving_pivot\": " + vec(d.moving_pivot) + ", \"length\": " + num(d.length);
      break;
    case DyadType::kPR:
      s += ", \"moving_pivot\": " + vec(d.moving_pivot) +
           ", \"line\": {\"point\": " + vec(d.line_point) +
           ", \"direction\": " + vec(d.line_direction) + ", \"frame\": \"fixed\"}";
      break;
    case DyadType::kRP:
      s += ", \"fixed_pivot\": " + vec(d.fixed_pivot) +
           ", \"line\": {\"point\": " + vec(d.line_point) +
           ", \"direction\": " + vec(d.line_direction) + ", \"frame\": \"moving\"}";
      break;
    case DyadType::kPP:
      s += ", \"angle_deg\": " + num(d.angle * kDeg);
      break;
  }
  return s + ", \"algebraic_residual\": " + num(d.algebraic_residual) + "}";
}

std::string candidateJson(const Evaluation& e, std::size_t rank, const std::string& ind) {
  const auto& k = e.keys;
  std::ostringstream o;
  const std::string in = ind + "  ";
  o << "{\n" << in << "\"rank\": " << rank << ",\n";
  o << in << "\"type\": " << str(e.linkage.typeName()) << ",\n";
  o << in << "\"recommended\": " << boolean(e.recommended) << ",\n";
  o << in << "\"dyads\": [" << dyadJson(e.linkage.a) << ", " << dyadJson(e.linkage.b) << "],\n";
  o << in << "\"driver\": " << e.driver << ",\n";
  o << in
    << "\"key_residuals\": " << list(k.size(), [&](std::size_t i) { return num(k[i].residual); })
    << ",\n";
  o << in << "\"max_residual\": " << num(e.max_residual) << ",\n";
  o << in << "\"key_origin_errors\": "
    << list(k.size(), [&](std::size_t i) { return num(k[i].origin_error); }) << ",\n";
  o << in << "\"key_rotation_errors_deg\": "
    << list(k.size(), [&](std::size_t i) { return num(k[i].rotation_error * kDeg); }) << ",\n";
  o << in << "\"max_rotation_error_deg\": " << num(e.max_rotation_error * kDeg) << ",\n";
  const bool angle = synthesis::driverIsAngle(e.linkage, e.driver);
  o << in << "\"key_driver_parameters\": "
    << list(k.size(), [&](std::size_t i) { return num(angle ? k[i].t * kDeg : k[i].t); }) << ",\n"
    << in << "\"driver_parameter\": " << str(angle ? "angle (deg)" : "slider travel (units)")
    << ",\n";
  o << in << "\"key_branches\": "
    << list(k.size(), [&](std::size_t i) { return std::to_string(k[i].sigma); }) << ",\n";
  o << in << "\"key_circuits\": "
    << list(k.size(), [&](std::size_t i) { return std::to_string(k[i].circuit); }) << ",\n";
  const auto& d = e.defects;
  o << in << "\"defects\": {\"circuit\": " << boolean(d.circuit)
    << ", \"branch\": " << boolean(d.branch) << ", \"order\": " << boolean(d.order)
    << ", \"transmission\": " << boolean(d.transmission)
    << ", \"link_ratio\": " << boolean(d.link_ratio)
    << ", \"unreachable\": " << boolean(d.unreachable) << "},\n";
  o << in << "\"grashof\": " << str(e.grashof) << ",\n";
  o << in
    << "\"grashof_condition\": " << (e.grashof_condition ? boolean(*e.grashof_condition) : "null")
    << ",\n";
  o << in << "\"driver_full_rotation\": " << boolean(e.driver_full_range) << ",\n";
  o << in << "\"transmission_angle_deg\": "
    << (e.transmission_min ? "[" + num(*e.transmission_min) + ", " + num(*e.transmission_max) + "]"
                           : "null")
    << ",\n";
  o << in << "\"link_lengths\": "
    << list(e.link_lengths.size(), [&](std::size_t i) { return num(e.link_lengths[i]); }) << ",\n";
  o << in << "\"link_ratio\": " << num(e.link_ratio) << "\n" << ind << "}";
  return o.str();
}

/// The coupler's motion over the driver's range as a pose CSV (u along the samples; the label
/// holds the driver's parameter).
std::string couplerCsv(const Evaluation& e, std::size_t n, const Keys& keys) {
  io::PoseTable t;
  t.lead = io::LeadColumns::kMotion;
  t.has_label = true;
  t.metadata.set("kind",
                 "coupler motion of a " + e.linkage.typeName() + " four-bar (dqmotion synthesize)");
  const bool angle = synthesis::driverIsAngle(e.linkage, e.driver);
  t.metadata.set("label",
                 angle ? "the driver's angle in degrees" : "the driver's slider travel (units)");
  t.metadata.set("u", "sample index / (samples - 1) along the first key's circuit");
  t.metadata.set("units", keys.units);
  t.metadata.set("frame", keys.frame);
  t.metadata.set("source", "synthesized from " + keys.name);
  const auto m = synthesis::couplerMotion(e, n);
  for (std::size_t i = 0; i < m.size(); ++i) {
    io::PoseRow r;
    r.u = m.size() > 1 ? double(i) / double(m.size() - 1) : 0.0;
    r.label = io::formatDouble(angle ? m[i].first * kDeg : m[i].first);
    r.pose = synthesis::toDualQuaternion(m[i].second);
    t.rows.push_back(std::move(r));
  }
  return io::formatPoseCsv(t, io::PoseColumns::kQuat);
}

/// A drawing's bytes by the output's extension: SVG text, or a PNG of the canvas 800 px wide.
std::string drawingBytes(const Canvas& c, const std::string& path) {
  if (std::filesystem::path(path).extension() == ".svg") return toSvg(c, 800);
#if DQM_HAVE_RENDER
  const auto [w, h] = canvasSize(c, 800);
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", toImage(c, w, h), buf))
    throw std::runtime_error("--drawing: the PNG encoder failed for " + path);
  return std::string(buf.begin(), buf.end());
#else
  throw std::runtime_error("--drawing " + path + ": this build has no PNG writer (use .svg)");
#endif
}

/// The frames of --animate as one H.264 MP4 (render::VideoWriter: written to a temporary and
/// renamed over the target by finish()); every frame in one view, the union of the frames' views.
void writeAnimation(std::vector<Canvas> frames, const std::string& path) {
#if DQM_HAVE_VIDEO
  if (frames.empty()) throw std::invalid_argument("--animate: the linkage has no motion to show");
  Vec2 lo = frames.front().lo, hi = frames.front().hi;
  for (const auto& f : frames) lo = lo.cwiseMin(f.lo), hi = hi.cwiseMax(f.hi);
  const int W = 800, H = 600;
  render::VideoWriterOptions vo;
  vo.fps = 30;
  vo.on_note = [](const std::string& n) { spdlog::info("dqmotion synthesize: " + n); };
  render::VideoWriter video(path, vo);
  for (auto& f : frames) {
    f.lo = lo;
    f.hi = hi;
    video.write(toImage(f, W, H));
  }
  const render::VideoResult r = video.finish();
  spdlog::info(text("dqmotion synthesize: ", path, ": ", r.frames, " frames, ", r.width, "x",
                    r.height, ", ", render::toString(r.codec)));
#else
  (void)frames;
  throw std::runtime_error("--animate " + path + ": this build has no video writer");
#endif
}

std::string degrees(double rad) {
  return num(rad * kDeg);
}
std::string vec3(const Vec3& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

std::string sphericalDyadJson(const synthesis::SphericalDyad& d) {
  return "{\"type\": \"RR\", \"fixed_axis\": " + vec3(d.fixed_axis) +
         ", \"moving_axis\": " + vec3(d.moving_axis) + ", \"arc_deg\": " + degrees(d.arc) +
         ", \"algebraic_residual\": " + num(d.algebraic_residual) + "}";
}

std::string sphericalCandidateJson(const synthesis::SphericalEvaluation& e, std::size_t rank,
                                   const std::string& ind) {
  const auto& k = e.keys;
  std::ostringstream o;
  const std::string in = ind + "  ";
  o << "{\n" << in << "\"rank\": " << rank << ",\n";
  o << in << "\"type\": \"RRRR\",\n";
  o << in << "\"recommended\": " << boolean(e.recommended) << ",\n";
  o << in << "\"dyads\": [" << sphericalDyadJson(e.linkage.a) << ", "
    << sphericalDyadJson(e.linkage.b) << "],\n";
  o << in << "\"driver\": " << e.driver << ",\n";
  o << in << "\"key_residuals\": "
    << list(k.size(), [&](std::size_t i) { return degrees(k[i].residual); }) << ",\n";
  o << in << "\"max_residual\": " << degrees(e.max_residual) << ",\n";
  o << in << "\"residual\": \"the coupler's rotation angle from each key (deg)\",\n";
  o << in << "\"key_driver_parameters\": "
    << list(k.size(), [&](std::size_t i) { return degrees(k[i].t); }) << ",\n"
    << in << "\"driver_parameter\": \"angle (deg)\",\n";
  o << in << "\"key_branches\": "
    << list(k.size(), [&](std::size_t i) { return std::to_string(k[i].sigma); }) << ",\n";
  o << in << "\"key_circuits\": "
    << list(k.size(), [&](std::size_t i) { return std::to_string(k[i].circuit); }) << ",\n";
  o << in << "\"defects\": {\"circuit\": " << boolean(e.circuit)
    << ", \"branch\": " << boolean(e.branch) << ", \"order\": " << boolean(e.order)
    << ", \"transmission\": " << boolean(e.transmission)
    << ", \"link_ratio\": " << boolean(e.link_ratio_defect)
    << ", \"unreachable\": " << boolean(e.unreachable) << "},\n";
  o << in << "\"grashof\": " << str(e.grashof) << ",\n";
  o << in << "\"grashof_condition\": " << boolean(e.grashof_condition) << ",\n";
  o << in << "\"driver_full_rotation\": " << boolean(e.driver_full_range) << ",\n";
  o << in << "\"transmission_angle_deg\": "
    << (e.transmission_min ? "[" + num(*e.transmission_min) + ", " + num(*e.transmission_max) + "]"
                           : "null")
    << ",\n";
  o << in << "\"link_arcs_deg\": " << list(4, [&](std::size_t i) { return degrees(e.arcs[i]); })
    << ",\n";
  o << in << "\"link_arcs\": \"ground, driver, coupler, follower\",\n";
  o << in << "\"link_ratio\": " << num(e.link_ratio) << "\n" << ind << "}";
  return o.str();
}

/// Spherical four-bars from the keys' rotations (docs/synthesis.md §9-11); their translations,
/// which no spherical linkage moves, are fitted by a sphere centre and reported.
int runSpherical(const SynthArgs& a, const Keys& k) {
  if (!a.region.empty())
    throw std::invalid_argument(
        "--pivot-region is for planar four-bars; a spherical one's axes meet at its centre");
  if (a.max_length > 0)
    throw std::invalid_argument("--max-length is for planar four-bars; use --max-arc DEG");
  if (a.dyads.find("RR") == std::string::npos)
    throw std::invalid_argument("--dyads " + a.dyads +
                                ": a spherical four-bar here is made of RR dyads only");
  std::vector<Mat3> rot;
  std::vector<Vec3> trans;
  for (const auto& q : k.poses) {
    rot.push_back(rotationMatrix(q.real));
    trans.push_back(translation(q));
  }
  if (rot.size() < 5)
    throw std::invalid_argument(k.name + ": found " + std::to_string(rot.size()) +
                                " key positions; spherical four-bar synthesis needs at least 5");
  for (const auto& n : k.notes) spdlog::info(text("dqmotion synthesize: ", n));
  synthesis::SphericalRankOptions ropt;
  ropt.min_transmission_deg = a.min_transmission;
  ropt.max_link_ratio = a.max_link_ratio;
  if (a.max_arc_deg > 0) ropt.max_arc = a.max_arc_deg / kDeg;
  const synthesis::SphericalSynthesisResult r = synthesis::synthesizeSpherical(rot, ropt);
  const synthesis::TranslationFit tf = synthesis::translationFit(rot, trans);
  const synthesis::SphericalEvaluation* best =
      r.candidates.empty() ? nullptr : &r.candidates.front();
  const bool anyGood = best && best->recommended;
  std::ostringstream j;
  j << "{\n  \"kind\": \"spherical-four-bar\",\n";
  j << "  \"units\": " << str(k.units) << ",\n";
  j << "  \"frame\": " << str(k.frame) << ",\n";
  j << "  \"keys\": " << rot.size() << ",\n";
  j << "  \"source\": " << str(k.name) << ",\n";
  j << "  \"method\": \"spherical G-manifold: u . (R v) = cos a linear in (vec(u v^T), cos a), the "
       "pencil of the five least right singular vectors with its rank-one conditions (McCarthy & "
       "Soh 2011 ch. 8; Ge et al. 2017); ranked by the coupler's rotation angle from each key "
       "(docs/synthesis.md)\",\n";
  j << "  \"residual_units\": \"deg\",\n";
  j << "  \"translations\": {\"note\": \"a spherical four-bar moves the rotations only; the keys' "
       "translations are fitted by one sphere centre (R_i q + d_i = c) and what that fit leaves "
       "is ignored\", \"spread\": "
    << num(tf.spread) << ", \"centre\": " << vec3(tf.centre)
    << ", \"moving_centre\": " << vec3(tf.moving_centre) << ", \"key_residuals\": "
    << list(tf.residuals.size(), [&](std::size_t i) { return num(tf.residuals[i]); })
    << ", \"rms\": " << num(tf.rms) << ", \"max\": " << num(tf.max) << "},\n";
  j << "  \"checks\": {\"min_transmission_deg\": " << num(a.min_transmission)
    << ", \"max_link_ratio\": " << num(a.max_link_ratio)
    << ", \"max_arc_deg\": " << (ropt.max_arc ? num(a.max_arc_deg) : "null") << "},\n";
  writeLinkageTail(
      j, r, best, anyGood,
      "no candidate: fewer than two real spherical dyads through the keys, or none within "
      "--max-arc",
      a.candidates, sphericalCandidateJson, sphericalDyadJson);

  io::AtomicFileSet files;
  auto parent = [](const std::string& p) {
    const std::filesystem::path f(p);
    if (f.has_parent_path()) std::filesystem::create_directories(f.parent_path());
  };
  parent(a.output);
  files.add(a.output).stream() << j.str();
  if (!a.coupler_csv.empty()) {
    if (!best) throw std::invalid_argument("--coupler-csv: no candidate linkage to move");
    // the coupler's full pose: its rotation, and the translation that keeps the fitted moving
    // centre q on the sphere centre c (d = c - R q, eqn S14)
    io::PoseTable t;
    t.lead = io::LeadColumns::kMotion;
    t.has_label = true;
    t.metadata.set("kind", "coupler motion of a spherical RRRR four-bar (dqmotion synthesize)");
    t.metadata.set("label", "the driver's angle in degrees");
    t.metadata.set("u", "sample index / (samples - 1) along the first key's circuit");
    t.metadata.set("units", k.units);
    t.metadata.set("frame", k.frame);
    t.metadata.set("source", "synthesized from " + k.name);
    const auto m = synthesis::sphericalCouplerMotion(*best, a.coupler_samples);
    for (std::size_t i = 0; i < m.size(); ++i) {
      io::PoseRow row;
      row.u = m.size() > 1 ? double(i) / double(m.size() - 1) : 0.0;
      row.label = io::formatDouble(m[i].first * kDeg);
      row.pose = dualQuatFromRigid(m[i].second, tf.centre - m[i].second * tf.moving_centre);
      t.rows.push_back(std::move(row));
    }
    parent(a.coupler_csv);
    files.add(a.coupler_csv).stream() << io::formatPoseCsv(t, io::PoseColumns::kQuat);
  }
  if (!a.drawing.empty()) {
    if (!best) throw std::invalid_argument("--drawing: no candidate linkage to draw");
    parent(a.drawing);
    files.add(a.drawing).stream() << drawingBytes(sphericalDrawing(*best, rot), a.drawing);
  }
  if (!a.animate.empty()) {
    if (!best) throw std::invalid_argument("--animate: no candidate linkage to move");
    parent(a.animate);
    std::vector<Canvas> frames;
    for (const auto& [t, R] : synthesis::sphericalCouplerMotion(*best, a.animate_frames))
      frames.push_back(sphericalFrame(*best, rot, R,
                                      "spherical RRRR " + best->grashof + "   crank " +
                                          io::formatDouble(std::round(t * kDeg * 10) / 10) +
                                          " deg"));
    writeAnimation(std::move(frames), a.animate);
  }
  files.commit();
  if (!best)
    spdlog::warn(text("dqmotion synthesize: no spherical candidate (", r.dyads.size(), " dyads, ",
                      r.excluded, " pairs excluded by --max-arc)"));
  else if (!anyGood)
    spdlog::warn(
        text("dqmotion synthesize: no candidate without defects; the best fit (spherical "
             "RRRR, max residual ",
             degrees(best->max_residual), " deg) is written, not recommended"));
  else
    spdlog::info(text("dqmotion synthesize: spherical RRRR ", best->grashof, ", max residual ",
                      degrees(best->max_residual), " deg (", r.candidates.size(), " candidates)"));
  spdlog::info(text("dqmotion synthesize: translations ignored: spread ", num(tf.spread),
                    ", the sphere-centre fit leaves ", num(tf.max), " ", k.units, " at most"));
  std::cout << a.output << "\n";
  if (!a.coupler_csv.empty()) std::cout << a.coupler_csv << "\n";
  if (!a.drawing.empty()) std::cout << a.drawing << "\n";
  if (!a.animate.empty()) std::cout << a.animate << "\n";
  return kOk;
}

int runSynthesize(const SynthArgs& a) {
  if (int rc = checkPaths("synthesize", {{"input", a.input}},
                          {{"-o", a.output},
                           {"--coupler-csv", a.coupler_csv},
                           {"--drawing", a.drawing},
                           {"--animate", a.animate}}))
    return rc;
  synthesis::DyadOptions dopt;
  dopt.types.clear();
  {
    std::stringstream ss(a.dyads);
    std::string t;
    while (std::getline(ss, t, ','))
      if (!t.empty()) dopt.types.push_back(synthesis::parseDyadType(t));
    if (dopt.types.empty()) throw std::invalid_argument("--dyads names no dyad type");
  }
  synthesis::RankOptions ropt;
  ropt.min_transmission_deg = a.min_transmission;
  ropt.max_link_ratio = a.max_link_ratio;
  if (a.max_length > 0) ropt.max_length = a.max_length;
  if (!a.region.empty()) {
    std::array<double, 4> r{};
    std::stringstream ss(a.region);
    std::string v;
    std::size_t i = 0;
    while (std::getline(ss, v, ',')) {
      if (i >= 4) throw std::invalid_argument("--pivot-region takes x0,y0,x1,y1");
      std::size_t used = 0;
      r[i++] = std::stod(v, &used);
      if (used != v.size() || !std::isfinite(r[i - 1]))
        throw std::invalid_argument("--pivot-region: '" + v + "' is not a number");
    }
    if (i != 4) throw std::invalid_argument("--pivot-region takes x0,y0,x1,y1");
    ropt.pivot_region = r;
  }

  const Keys k = readKeys(a);
  if (a.kind == "spherical" ||
      (a.kind == "auto" && std::any_of(k.poses.begin(), k.poses.end(), [&](const auto& q) {
         return !synthesis::planarPose(q, a.planar_tolerance).has_value();
       }))) {
    if (a.kind == "auto")
      spdlog::info(
          "dqmotion synthesize: the key positions are not planar: spherical four-bar "
          "synthesis from their rotations (--kind planar insists on planar)");
    return runSpherical(a, k);
  }
  std::vector<PlanarPose> keys;
  std::vector<std::string> bad;
  for (std::size_t i = 0; i < k.poses.size(); ++i) {
    std::string why;
    if (auto p = synthesis::planarPose(k.poses[i], a.planar_tolerance, &why))
      keys.push_back(*p);
    else
      bad.push_back("key " + std::to_string(i + 1) +
                    (k.labels[i].empty() ? "" : " (" + k.labels[i] + ")") + ": " + why);
  }
  if (!bad.empty()) {
    std::string msg =
        k.name + ": " + std::to_string(bad.size()) + " of " + std::to_string(k.poses.size()) +
        " key positions are not planar (a planar four-bar needs rotations about z and x, y "
        "translations): ";
    for (std::size_t i = 0; i < bad.size() && i < 5; ++i) msg += (i ? "; " : "") + bad[i];
    if (bad.size() > 5) msg += "; ...";
    throw std::invalid_argument(msg);
  }
  if (keys.size() < 5)
    throw std::invalid_argument(k.name + ": found " + std::to_string(keys.size()) +
                                " planar key positions; four-bar synthesis needs at least 5");
  for (const auto& n : k.notes) spdlog::info(text("dqmotion synthesize: ", n));

  const synthesis::SynthesisResult r = synthesis::synthesize(keys, dopt, ropt);
  const Evaluation* best = r.candidates.empty() ? nullptr : &r.candidates.front();
  const bool anyGood = best && best->recommended;
  std::ostringstream j;
  j << "{\n  \"kind\": \"planar-four-bar\",\n";
  j << "  \"units\": " << str(k.units) << ",\n";
  j << "  \"frame\": " << str(k.frame) << ",\n";
  j << "  \"keys\": " << keys.size() << ",\n";
  j << "  \"source\": " << str(k.name) << ",\n";
  j << "  \"method\": \"image-space G-manifold fitting (Ge, Purwar, Zhao, Deshpande 2017); ranked "
       "by the "
       "geometric error at the keys (docs/synthesis.md)\",\n";
  j << "  \"dyad_types\": " << list(dopt.types.size(), [&](std::size_t i) {
    return str(synthesis::toString(dopt.types[i]));
  }) << ",\n";
  j << "  \"scale\": " << num(r.scale) << ",\n";
  j << "  \"checks\": {\"min_transmission_deg\": " << num(a.min_transmission)
    << ", \"max_link_ratio\": " << num(a.max_link_ratio)
    << ", \"max_length\": " << (ropt.max_length ? num(*ropt.max_length) : "null")
    << ", \"pivot_region\": "
    << (ropt.pivot_region ? list(4, [&](std::size_t i) { return num((*ropt.pivot_region)[i]); })
                          : "null")
    << "},\n";
  writeLinkageTail(j, r, best, anyGood,
                   "no candidate: no pair of the dyads found satisfies the constraints",
                   a.candidates, candidateJson, dyadJson);

  io::AtomicFileSet files;
  auto parent = [](const std::string& p) {
    const std::filesystem::path f(p);
    if (f.has_parent_path()) std::filesystem::create_directories(f.parent_path());
  };
  parent(a.output);
  files.add(a.output).stream() << j.str();
  if (!a.coupler_csv.empty()) {
    if (!best) throw std::invalid_argument("--coupler-csv: no candidate linkage to move");
    parent(a.coupler_csv);
    files.add(a.coupler_csv).stream() << couplerCsv(*best, a.coupler_samples, k);
  }
  if (!a.drawing.empty()) {
    if (!best) throw std::invalid_argument("--drawing: no candidate linkage to draw");
    parent(a.drawing);
    files.add(a.drawing).stream() << drawingBytes(planarDrawing(*best, keys), a.drawing);
  }
  if (!a.animate.empty()) {
    if (!best) throw std::invalid_argument("--animate: no candidate linkage to move");
    parent(a.animate);
    std::vector<Canvas> frames;
    const bool angle = synthesis::driverIsAngle(best->linkage, best->driver);
    for (const auto& [t, pose] : synthesis::couplerMotion(*best, a.animate_frames))
      frames.push_back(planarFrame(
          *best, keys, pose,
          best->linkage.typeName() + " " + best->grashof + "   " +
              (angle ? "crank " + io::formatDouble(std::round(t * kDeg * 10) / 10) + " deg"
                     : "slider " + io::formatDouble(t))));
    writeAnimation(std::move(frames), a.animate);
  }
  files.commit();
  if (!best)
    spdlog::warn(text("dqmotion synthesize: no candidate linkage (", r.dyads.size(), " dyads, ",
                      r.excluded, " pairs excluded by --max-length / --pivot-region)"));
  else if (!anyGood)
    spdlog::warn(text("dqmotion synthesize: no candidate without defects; the best fit (",
                      best->linkage.typeName(), ", max residual ",
                      io::formatDouble(best->max_residual), ") is written, not recommended"));
  else
    spdlog::info(text("dqmotion synthesize: ", best->linkage.typeName(), " ", best->grashof,
                      ", max residual ", io::formatDouble(best->max_residual), " ", k.units, " (",
                      r.candidates.size(), " candidates)"));
  std::cout << a.output << "\n";
  if (!a.coupler_csv.empty()) std::cout << a.coupler_csv << "\n";
  if (!a.drawing.empty()) std::cout << a.drawing << "\n";
  if (!a.animate.empty()) std::cout << a.animate << "\n";
  return kOk;
}

Registrar reg_synthesize(
    "synthesize",
    "Synthesize planar (4R, slider-crank, ...) or spherical four-bar linkages through key "
    "positions",
    35, [](CLI::App& app) -> Handler {
      auto a = std::make_shared<SynthArgs>();
      app.footer(
          "IN is any pose file dqmotion reads (pose CSV, paper table, session JSON, seed .txt, "
          "TRC,\n"
          "landmark JSONL; a key-position track is taken, or --track NAME). The keys must be "
          "planar:\n"
          "rotations about z with x, y translations; at least 5 (exact for 5, least squares for "
          "more).\n"
          "Dyads (RR, PR = slider on a fixed line, RP = fixed pivot on a coupler line, PP) come "
          "from the\n"
          "image-space G-manifold fit (Ge et al. 2017); every pair is a candidate four-bar, ranked "
          "by\n"
          "the coupler's geometric distance from each key, with circuit, branch and order "
          "defects,\n"
          "Grashof type, transmission angle and link ratio (docs/synthesis.md). Defective "
          "candidates\n"
          "are flagged and never recommended; when none is free of defects the JSON says so.\n"
          "Spatial keys (or --kind spherical) give spherical four-bars from the keys' rotations\n"
          "(spherical RR dyads: a fixed and a moving axis through one centre, u . R v = cos a);\n"
          "the translations they ignore are fitted by a sphere centre and reported.\n\n"
          "Examples:\n"
          "  dqmotion synthesize table_3_1_planar.csv -o linkage.json --drawing linkage.svg\n"
          "  dqmotion synthesize keys.csv -o l.json --dyads RR --max-length 400 --pivot-region "
          "-300,-300,300,0\n"
          "  dqmotion synthesize keys.csv -o l.json --coupler-csv coupler.csv --coupler-samples "
          "721\n"
          "  dqmotion synthesize table_3_2_spatial.csv -o sph.json --drawing sph.png --animate "
          "sph.mp4");
      app.add_option("input", a->input,
                     "key positions (any pose file or a session; - = standard input)")
          ->required()
          ->check(existingInput());
      app.add_option("-o,--output", a->output, "linkage JSON")->required();
      app.add_option("--format", a->format, std::string("input format: ") + io::formatNames())
          ->capture_default_str();
      app.add_option("--track", a->track,
                     "the track holding the key positions (multi-track inputs)");
      app.add_option("--dyads", a->dyads, "dyad types to synthesize, comma-separated: RR,PR,RP,PP")
          ->check(CLI::Validator(
              [](std::string& v) -> std::string {
                std::stringstream ss(v);
                std::string t;
                bool any = false;
                while (std::getline(ss, t, ',')) {
                  if (t != "RR" && t != "PR" && t != "RP" && t != "PP")
                    return "unknown dyad type '" + t + "'";
                  any = true;
                }
                return any ? std::string() : std::string("no dyad type named");
              },
              "RR,PR,RP,PP", "dyad types"))
          ->capture_default_str();
      app.add_option("--candidates", a->candidates, "candidates listed in the JSON (1 ... 1000)")
          ->check(CLI::Range(std::size_t{1}, std::size_t{1000}))
          ->capture_default_str();
      app.add_option("--pivot-region", a->region,
                     "x0,y0,x1,y1: fixed pivots inside (PR lines must cross it)")
          ->check(CLI::Validator(
              [](std::string& v) -> std::string {
                std::stringstream ss(v);
                std::string t;
                int n = 0;
                while (std::getline(ss, t, ',')) {
                  char* end = nullptr;
                  const double x = std::strtod(t.c_str(), &end);
                  if (t.empty() || *end != '\0' || !std::isfinite(x))
                    return "'" + t + "' is not a number";
                  ++n;
                }
                return n == 4 ? std::string() : std::string("takes four numbers x0,y0,x1,y1");
              },
              "x0,y0,x1,y1", "region"));
      app.add_option("--max-length", a->max_length,
                     "no link longer than this (units of the keys): ground, crank, coupler, "
                     "follower where they exist")
          ->check(CLI::PositiveNumber);
      app.add_option("--min-transmission", a->min_transmission,
                     "transmission angle within [min, 180 - min] degrees between the keys")
          ->check(CLI::Range(0.0, 90.0))
          ->capture_default_str();
      app.add_option("--max-link-ratio", a->max_link_ratio, "longest / shortest link at most this")
          ->check(CLI::Range(1.0, 1e12))
          ->capture_default_str();
      app.add_option("--planar-tolerance", a->planar_tolerance,
                     "largest tilt (|Q_x, Q_y| / |Q|) and relative z translation of a planar key")
          ->check(CLI::PositiveNumber)
          ->capture_default_str();
      app.add_option("--coupler-csv", a->coupler_csv,
                     "also write the coupler's motion over the driver (pose CSV)");
      app.add_option("--coupler-samples", a->coupler_samples, "samples of --coupler-csv")
          ->check(CLI::Range(2, 1000000))
          ->capture_default_str();
      app.add_option("--drawing", a->drawing, "also draw the linkage at every key (.svg or .png)");
      app.add_option("--animate", a->animate,
                     "also a video of the linkage moving through its circuit (.mp4, H.264)");
      app.add_option("--animate-frames", a->animate_frames, "frames of --animate (30 per second)")
          ->check(CLI::Range(2, 100000))
          ->capture_default_str();
      app.add_option("--kind", a->kind,
                     "auto (planar keys: planar, else spherical), planar or spherical")
          ->check(CLI::IsMember({"auto", "planar", "spherical"}))
          ->capture_default_str();
      app.add_option("--max-arc", a->max_arc_deg, "spherical: no link arc larger than this (degrees)")
          ->check(CLI::Range(0.0, 180.0));
      return [a]() -> int {
        const auto ext = std::filesystem::path(a->drawing).extension();
        if (!a->drawing.empty() && ext != ".svg" && ext != ".png") {
          spdlog::error("dqmotion synthesize: --drawing must end in .svg or .png");
          return kUsage;
        }
        std::string aext = std::filesystem::path(a->animate).extension().string();
        for (char& ch : aext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
        if (!a->animate.empty() && aext != ".mp4") {
          spdlog::error("dqmotion synthesize: --animate must end in .mp4 (H.264)");
          return kUsage;
        }
        return runSynthesize(*a);
      };
    });

}  // namespace

}  // namespace dqm::cli
