// dqmotion io: conversions between every file format through one track model (convert.hpp).
#include "dqm/io/convert.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <utility>
#include <stdexcept>

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/camera_frame.hpp"
#include "dqm/capture/joint_angles.hpp"
#include "dqm/capture/quality.hpp"
#include "dqm/capture/recorder.hpp"
#include "dqm/io/atomic_file.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/gltf.hpp"
#include "dqm/io/landmarks_jsonl.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/pose_values.hpp"
#include "dqm/io/text.hpp"
#if __has_include("dqm/io/pose_csv.hpp")
#include "dqm/io/pose_csv.hpp"
#define DQM_IO_HAVE_POSE_CSV 1
#endif

namespace dqm::io {

namespace {

std::string lowerExtension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string canon(std::string_view s) {
  std::string o;
  for (char c : s) {
    const char l = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    o += (l == ' ' || l == '_') ? '-' : l;
  }
  return o;
}

/// True when the first line of `text` that is neither blank nor a `#` comment is `header`.
bool firstDataLineIs(std::string_view text, std::string_view header) {
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t nl = std::min(text.find('\n', at), text.size());
    const std::string_view l = trim(text.substr(at, nl - at));
    at = nl + 1;
    if (l.empty() || l.front() == '#') continue;
    return l == header;
  }
  return false;
}

}  // namespace

std::string fileSlug(const std::string& name) {
  std::string o;
  for (char c : name) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '.' || c == '_')
      o += static_cast<char>(std::tolower(u));
    else if (!o.empty() && o.back() != '-')
      o += '-';
  }
  while (!o.empty() && o.back() == '-') o.pop_back();
  return o.empty() ? "track" : o;
}

void selectParts(TrackSet& set, const std::vector<std::string>& parts) {
  if (parts.empty()) return;
  std::vector<PoseTrack> kept;
  std::set<std::size_t> used;
  for (const auto& want : parts) {
    const std::string w = canon(want);
    bool any = false;
    for (std::size_t i = 0; i < set.tracks.size(); ++i) {
      const auto& t = set.tracks[i];
      const bool all = (w == "all-joints" && t.kind == capture::PartKind::kJoint) ||
                       (w == "all-limbs" && t.kind == capture::PartKind::kLimb) ||
                       (w == "all-hands" && t.kind == capture::PartKind::kHand);
      if (all || canon(t.name) == w || (t.part && canon(t.partSlug()) == w) || fileSlug(t.name) == w) {
        any = true;
        if (used.insert(i).second) kept.push_back(t);
      }
    }
    if (!any) {
      std::string have;
      for (const auto& t : set.tracks) have += (have.empty() ? "" : ", ") + t.name;
      throw std::invalid_argument("--parts: no track named '" + want + "' (the input has: " + have + ")");
    }
  }
  set.tracks = std::move(kept);
}

// ------------------------------------------------------------------ from files

TrackSet tracksFromSeed(const SeedFile& f, int width, int height) {
  TrackSet set;
  set.width = width;
  set.height = height;
  set.notes = f.assumptions;
  const capture::PartKind kind = f.kind == SeedKind::kJointMotion  ? capture::PartKind::kJoint
                                 : f.kind == SeedKind::kLimbMotion ? capture::PartKind::kLimb
                                                                  : capture::PartKind::kHand;
  for (const auto& p : f.parts) {
    PoseTrack t;
    t.name = p.name;
    t.part = partFromText(p.name);
    t.kind = kind;
    t.space = f.mode == SeedMode::kPlanar ? capture::Space::kPlanar : capture::Space::kSpatial;
    t.key_positions = f.key_positions;
    t.what = f.key_positions ? "key positions" : "captured";
    for (const auto& q : p.poses) t.poses.emplace_back(q);
    t.source = "seed app .txt";
    set.tracks.push_back(std::move(t));
  }
  return set;
}

TrackSet tracksFromPaperTable(const PaperTable& table, int width, int height) {
  // What the seed app's saveKey would have written for these key positions (Q, then eqn 2.6 as
  // printed = -d), imported like any seed file: one conversion into W for all inputs.
  SeedKind kind = table.layout == PaperLayout::kLimb ? SeedKind::kLimbMotion : SeedKind::kKeyPositionCapture;
  std::string text = seedHeader(kind) + "-key positions\n";
  const std::string partName = table.layout != PaperLayout::kLimb ? "right hand"
                               : table.name.find("spine") != std::string::npos ? "spine"
                                                                               : "right upper leg";
  if (kind == SeedKind::kLimbMotion) text += partName + "\n";
  for (const auto& row : table.rows) {
    // the app held spatial real parts scalar-first and computed its dual part from them as if
    // scalar-last: take the printed numbers literally, as the app did (design §8)
    const DualQuaternion literal = table.layout == PaperLayout::kSpatialHand
                                       ? DualQuaternion::fromArray(row.printed)
                                       : toPose(table.layout, row.printed);
    const Vec3 d = translationSeedEqn26AsPrinted(literal);
    const auto r = table.layout == PaperLayout::kSpatialHand
                       ? std::array<double, 4>{row.printed[0], row.printed[1], row.printed[2], row.printed[3]}
                       : literal.real.array();
    text += formatDouble(r[0]) + "," + formatDouble(r[1]) + "," + formatDouble(r[2]) + "," +
            formatDouble(r[3]) + " " + formatDouble(d.x()) + "," + formatDouble(d.y()) + "," +
            formatDouble(d.z()) + "\n";
  }
  SeedOptions so;
  so.width = width;
  so.height = height;
  SeedFile f = parseSeedTxt(text, table.name, so);
  TrackSet set = tracksFromSeed(f, width, height);
  for (auto& t : set.tracks) {
    t.name = table.name;
    t.source = "seed report " + table.name;
    // Table 4.2 is the spine; Table 4.1 does not say which femur (left or right upper leg)
    if (table.layout == PaperLayout::kLimb)
      t.part = partName == "spine" ? std::optional(capture::BodyPart::of(capture::Limb::kSpine)) : std::nullopt;
  }
  set.notes.insert(set.notes.begin(), "paper table " + table.name +
                                          " converted into W as the seed app would have exported "
                                          "and dqmotion imports it");
  set.source = table.name;
  return set;
}

std::string formatPointsCsv(const PoseMetadata& metadata, const std::vector<PointRow>& rows) {
  auto text = [](const std::string& s, const char* what) -> const std::string& {
    if (s.find_first_of(",\"\r\n") != std::string::npos)
      throw std::invalid_argument(std::string("points CSV: ") + what + " '" + s + "' holds a comma, quote or line break");
    return s;
  };
  auto number = [](double v) {
    if (!std::isfinite(v)) throw std::invalid_argument("points CSV: cannot write a non-finite number");
    return formatDouble(v);
  };
  auto line = [](const std::string& l) -> const std::string& {
    if (l.find_first_of("\r\n") != std::string::npos)
      throw std::invalid_argument("points CSV: a header line holds a line break");
    return l;
  };
  std::string s;
  for (const auto& c : metadata.comments) s += "# " + line(c) + "\n";
  for (const auto& [k, v] : metadata.entries) s += "# " + line(k) + ": " + line(v) + "\n";
  s += std::string(kPointsCsvHeader) + "\n";
  for (const PointRow& r : rows) {
    s += number(r.t) + "," + std::to_string(r.frame) + "," + text(r.part, "part") + ",";
    s += r.point ? number(r.point->x()) + "," + number(r.point->y()) + "," + number(r.point->z()) : ",,";
    s += "," + text(r.status, "status") + "\n";
  }
  return s;
}

TrackSet tracksFromPointsCsv(std::string_view text, const std::string& name) {
  TrackSet set;
  set.source = name;
  std::map<std::string, std::string> meta;
  std::vector<std::string> order;       // parts in the order they first appear
  std::map<std::string, PoseTrack> by;  // part slug -> track
  bool header = false;
  std::size_t lineNo = 0;
  for (std::string_view line : split(text, '\n')) {
    ++lineNo;
    line = trim(line);
    if (line.empty()) continue;
    if (line.front() == '#') {
      if (header) throw ParseError(name, lineNo, "", "a comment after the header");
      const std::string_view c = trim(line.substr(1));
      if (const auto colon = c.find(':'); colon != std::string_view::npos)
        meta[std::string(trim(c.substr(0, colon)))] = std::string(trim(c.substr(colon + 1)));
      continue;
    }
    if (!header) {
      if (line != kPointsCsvHeader)
        throw ParseError(name, lineNo, "", "expected the points header " + std::string(kPointsCsvHeader));
      header = true;
      continue;
    }
    const auto f = split(line, ',');
    if (f.size() != 7)
      throw ParseError(name, lineNo, "", std::to_string(f.size()) + " fields, expected 7 (" + kPointsCsvHeader + ")");
    const auto t = parseFinite(f[0]);
    if (!t) throw ParseError(name, lineNo, "t", "not a number: '" + excerpt(f[0]) + "'");
    const auto fr = parseFinite(f[1]);
    if (!fr || *fr != std::floor(*fr)) throw ParseError(name, lineNo, "frame", "not a whole number: '" + excerpt(f[1]) + "'");
    const std::string part(trim(f[2]));
    const auto bp = partFromText(part);
    if (!bp || bp->kind != capture::PartKind::kJoint)
      throw ParseError(name, lineNo, "part", "not a joint: '" + excerpt(part) + "'");
    std::optional<Vec3> p;
    const bool empty = trim(f[3]).empty() && trim(f[4]).empty() && trim(f[5]).empty();
    if (!empty) {
      const char* axis[3] = {"x", "y", "z"};
      Vec3 v = Vec3::Zero();
      for (int k = 0; k < 3; ++k) {
        const auto x = parseFinite(f[static_cast<std::size_t>(3 + k)]);
        if (!x) throw ParseError(name, lineNo, axis[k], "not a number: '" + excerpt(f[static_cast<std::size_t>(3 + k)]) + "'");
        v[k] = *x;
      }
      p = v;
    }
    auto [it, fresh] = by.try_emplace(part);
    PoseTrack& tr = it->second;
    if (fresh) {
      order.push_back(part);
      tr.name = capture::name(*bp);
      tr.part = *bp;
      tr.kind = capture::PartKind::kJoint;
    }
    if (!tr.t.empty() && *t < tr.t.back()) throw ParseError(name, lineNo, "t", "time goes back for " + part);
    tr.t.push_back(*t);
    tr.frame.push_back(static_cast<std::int64_t>(*fr));
    // a joint as a pose: identity rotation, d = the point (as a TRC marker is read)
    tr.poses.push_back(p ? std::optional<DualQuaternion>(dualQuatFromRotationTranslation(Quaternion::identity(), *p))
                         : std::nullopt);
  }
  if (!header) throw ParseError(name, lineNo, "", "no header row (empty or truncated file)");
  if (order.empty()) throw ParseError(name, lineNo, "", "no rows after the header (truncated file?)");
  const std::string frame = meta["frame"], units = meta["units"];
  if (frame.rfind("C ", 0) == 0 || frame == "C" || units == "m") set.frame = capture::PoseFrame::kCamera;
  if (const auto x = meta["image size"].find('x'); x != std::string::npos) {
    const auto w = parseFinite(std::string_view(meta["image size"]).substr(0, x));
    const auto h = parseFinite(std::string_view(meta["image size"]).substr(x + 1));
    if (w && h && *w >= 1 && *h >= 1) set.width = static_cast<int>(*w), set.height = static_cast<int>(*h);
  }
  const bool keys = meta["kind"] == "key positions";
  double fps = 0;
  if (const auto v = parseFinite(meta["fps"].substr(0, meta["fps"].find(' ')))) fps = *v;
  for (const auto& part : order) {
    PoseTrack& tr = by[part];
    tr.space = capture::spaceFromString(meta["mode"]).value_or(capture::Space::kSpatial);
    tr.key_positions = keys;
    tr.what = keys ? "key positions" : "captured";
    tr.fps = fps;
    tr.source = meta.count("source") ? meta["source"] : name;
    set.tracks.push_back(std::move(tr));
  }
  set.notes.push_back("points table read as joint trajectories (identity rotation, d = the point)");
  return set;
}

TrackSet tracksFromTrc(const TrcFile& f) {
  TrackSet set;
  set.notes = f.assumptions;
  set.notes.push_back("TRC markers read as joint trajectories (identity rotation, d = the marker)");
  set.source = f.source.empty() ? f.file_name : f.source;
  if (f.metric) set.frame = capture::PoseFrame::kCamera;  // metres in C (the note's frame=C)
  for (std::size_t j = 0; j < f.data.markers.size(); ++j) {
    PoseTrack t;
    t.name = f.data.markers[j];
    if (f.what == "key positions") {  // the note's what= (issue 13 item 7)
      t.key_positions = true;
      t.what = f.what;
    }
    // a marker named as a joint follows that joint; other markers (heels, toes) no known part
    if (const auto bp = partFromText(t.name); bp && bp->kind == capture::PartKind::kJoint) t.part = bp;
    t.kind = capture::PartKind::kJoint;
    t.space = capture::Space::kSpatial;
    t.fps = f.data.data_rate;
    t.source = set.source;
    for (std::size_t k = 0; k < f.data.times.size(); ++k) {
      t.t.push_back(f.data.times[k]);
      t.frame.push_back(k < f.frame_numbers.size() ? f.frame_numbers[k] - 1 : static_cast<std::int64_t>(k));
      const auto& p = f.data.positions[k][j];
      if (p)
        t.poses.emplace_back(dualQuatFromRotationTranslation(Quaternion::identity(), *p));
      else
        t.poses.emplace_back(std::nullopt);
    }
    set.tracks.push_back(std::move(t));
  }
  return set;
}

TrackSet tracksFromSession(const Session& s) {
  TrackSet set;
  if (s.source.width > 0) set.width = s.source.width;
  if (s.source.height > 0) set.height = s.source.height;
  set.source = s.source.path;
  for (const auto& c : s.captures) {
    if (const auto f = c.metadata.find("frame"); f != c.metadata.end()) {
      const auto pf = capture::poseFrameFromString(f->second);
      if (!pf) throw std::invalid_argument("session capture '" + c.name + "': frame '" + f->second + "' is not pixels or camera");
      if (c.name != s.captures.front().name && *pf != set.frame)
        throw std::invalid_argument("session: captures in different frames (pixels and camera) cannot be read as one set");
      set.frame = *pf;
    }
    auto base = [&] {
      PoseTrack t;
      t.name = c.name;
      t.part = partFromText(c.part);
      t.kind = c.kind;
      t.space = c.space;
      t.fps = c.fps;
      t.source = c.source;
      return t;
    };
    if (!c.samples.empty()) {
      PoseTrack t = base();
      t.what = c.metadata.count("what") ? c.metadata.at("what") : "captured";
      t.motion = c.metadata.count("motion") > 0;
      // a motion's u where its samples carry one (else, as before, its parameter is in t)
      const bool haveU = t.motion && std::any_of(c.samples.begin(), c.samples.end(),
                                                 [](const SessionSample& sm) { return sm.u.has_value(); });
      const bool noTimes = haveU && c.metadata.count("time") && c.metadata.at("time") == "none (t = u)";
      for (const auto& sm : c.samples) {
        if (!noTimes) t.t.push_back(sm.t);
        if (haveU) t.u.push_back(sm.u.value_or(NAN));  // NaN: a row in a gap
        t.frame.push_back(sm.frame);
        t.poses.push_back(sm.pose);
      }
      set.tracks.push_back(std::move(t));
    }
    if (!c.key_positions.empty()) {
      PoseTrack t = base();
      if (!c.samples.empty()) t.name = c.name + " key positions";
      t.key_positions = true;
      t.what = "key positions";
      for (const auto& k : c.key_positions) {
        t.t.push_back(k.t);
        t.frame.push_back(k.frame);
        t.poses.emplace_back(k.pose);
      }
      set.tracks.push_back(std::move(t));
    }
  }
  return set;
}

namespace {

/// The 33 body landmarks of every frame in the capture's frame: C by capture::CameraFramer (the
/// recorder's placement, issue 12), W by design §3's conversion; nullopt where a frame has no pose
/// or its body could not be placed in C.
LandmarkTable bodyLandmarks(const std::vector<capture::LandmarkFrame>& frames, const FrameChoice& fc) {
  LandmarkTable tab;
  std::optional<capture::CameraFramer> framer;
  if (fc.frame == capture::PoseFrame::kCamera && fc.camera) framer.emplace(*fc.camera);
  for (const auto& f : frames) {
    tab.t.push_back(f.t);
    tab.frame.push_back(f.frame);
    std::array<std::optional<Vec3>, capture::pose::kCount> row{};
    std::optional<capture::WorldPose> wp;
    if (framer)
      wp = framer->place(f).frame.pose;
    else if (fc.frame != capture::PoseFrame::kCamera)
      wp = capture::toWorld(f).pose;
    if (wp)
      for (int i = 0; i < capture::pose::kCount; ++i)
        if (wp->p[static_cast<std::size_t>(i)].allFinite()) row[static_cast<std::size_t>(i)] = wp->p[static_cast<std::size_t>(i)];
    tab.points.push_back(row);
  }
  return tab;
}

}  // namespace

TrackSet tracksFromLandmarks(const std::vector<capture::LandmarkFrame>& frames,
                             const std::string& source, const CaptureSettings& o) {
  if (frames.empty()) throw std::invalid_argument(source + ": no landmark frames");
  const capture::Space space = o.space;
  std::vector<capture::Joint> joints;
  std::vector<capture::Limb> limbs;
  std::vector<capture::Hand> hands;
  if (o.parts.empty()) {
    for (const auto& j : capture::allJoints()) joints.push_back(j.joint);
    for (const auto& l : capture::allLimbs()) limbs.push_back(l.limb);
    hands.push_back(capture::Hand::kRight);
  } else {
    for (const auto& p : o.parts) {
      std::vector<capture::BodyPart> bps;
      if (const auto h = partFromText(p); h && h->kind == capture::PartKind::kHand)
        bps.push_back(*h);
      else
        bps = capture::parseBodyParts(p);  // also all-joints / all-limbs; throws naming p
      for (const auto& bp : bps) {
        if (bp.kind == capture::PartKind::kJoint && std::find(joints.begin(), joints.end(), bp.joint()) == joints.end())
          joints.push_back(bp.joint());
        if (bp.kind == capture::PartKind::kLimb && std::find(limbs.begin(), limbs.end(), bp.limb()) == limbs.end())
          limbs.push_back(bp.limb());
        if (bp.kind == capture::PartKind::kHand && std::find(hands.begin(), hands.end(), bp.hand()) == hands.end())
          hands.push_back(bp.hand());
      }
    }
  }
  std::vector<capture::CaptureMode> modes;
  if (!joints.empty()) modes.push_back(capture::CaptureMode::joints(joints, space, true));
  if (!limbs.empty()) modes.push_back(capture::CaptureMode::limbs(limbs, space, true));
  for (auto h : hands) modes.push_back(capture::CaptureMode::hand(h, space, true));  // poses kept too
  // One person, never two (issue 12 item 6): only the chosen segment is captured.
  const auto splits = capture::findIdentitySplits(frames);
  const capture::SegmentSelection sel = capture::selectSegment(frames, splits, o.segment);
  const std::span<const capture::LandmarkFrame> kept(frames.data() + sel.begin, sel.end - sel.begin);
  const std::vector<capture::LandmarkFrame> segment(kept.begin(), kept.end());
  // The frame: C by PnP of the world landmarks (the default for spatial capture), or W.
  const FrameChoice fc = resolveFrame(o.camera, space, kept);
  TrackSet set;
  set.width = frames.front().width;
  set.height = frames.front().height;
  set.source = source;
  set.frame = fc.frame;
  set.camera = fc.camera;
  if (fc.camera) set.notes.push_back("camera: " + capture::describe(*fc.camera));
  if (!fc.note.empty()) set.notes.push_back(fc.note);
  if (!splits.empty()) {
    std::string w = "WARNING: the tracker switched people " + std::to_string(splits.size()) + " time(s):";
    for (const auto& sp : splits) w += " frame " + std::to_string(sp.frame) + " (" + sp.why + ");";
    set.notes.push_back(w + " captured segment " + sel.description);
  }
  if (o.parts.empty()) set.body_landmarks = bodyLandmarks(segment, fc);
  double fps = 0;
  if (segment.size() >= 2 && segment.back().t > segment.front().t)
    fps = static_cast<double>(segment.size() - 1) / (segment.back().t - segment.front().t);
  for (const auto& m : modes) {
    capture::RecorderOptions ro;
    ro.mode = m;
    ro.frame = fc.frame;
    ro.camera = fc.camera;
    if (fc.frame == capture::PoseFrame::kCamera) ro.keys = capture::KeyPositionOptions::metricDefaults();
    const capture::Capture c = capture::captureSequence(segment, ro);
    TrackSet part = tracksFromCapture(c, source, fps);
    for (auto& t : part.tracks) set.tracks.push_back(std::move(t));
    set.notes.push_back("captured " + capture::describe(m) + " from the landmarks");
    capture::CaptureQuality q = capture::assessCapture(c);  // issue 12 item 7
    q.frames_read = frames.size();
    for (const auto& l : capture::describe(q)) set.notes.push_back("quality: " + l);
  }
  return set;
}

// `timed` (when given): per track of the capture, whether its poses came with times (a paper
// table's do not: their t is the row number, which is no time of the motion's).
capture::Capture captureFromTracks(const TrackSet& set, std::vector<bool>* timed) {
  capture::Capture c;
  c.width = set.width;
  c.height = set.height;
  c.frame = set.frame;
  c.camera = set.camera;
  for (const auto& pt : set.tracks) {
    // the track's part; else its name's (a joint or limb), else the right hand
    capture::BodyPart part = capture::BodyPart::of(capture::Hand::kRight);
    if (pt.part)
      part = *pt.part;
    else if (pt.kind != capture::PartKind::kHand)
      if (auto p = capture::parseBodyPart(pt.name)) part = *p;
    std::vector<capture::PoseSample> samples;
    for (std::size_t i = 0; i < pt.poses.size(); ++i) {
      if (!pt.poses[i]) continue;
      capture::PoseSample s;
      s.t = i < pt.t.size() ? pt.t[i] : static_cast<double>(i);
      s.frame = i < pt.frame.size() ? pt.frame[i] : static_cast<std::int64_t>(i);
      s.pose = *pt.poses[i];
      samples.push_back(s);
    }
    if (pt.motion) continue;  // designed motions are recomputed from their definitions
    capture::Track* target = nullptr;
    if (pt.key_positions)
      for (auto& t : c.tracks)
        if (t.part == part && t.key_positions.empty()) target = &t;
    if (!target) {
      c.tracks.push_back({});
      target = &c.tracks.back();
      target->part = part;
      c.mode.parts.push_back(part);
    }
    if (timed) {
      timed->resize(c.tracks.size(), false);
      (*timed)[static_cast<std::size_t>(target - c.tracks.data())] =
          (*timed)[static_cast<std::size_t>(target - c.tracks.data())] || !pt.t.empty();
    }
    if (pt.key_positions) {
      target->key_positions = std::move(samples);
    } else {
      target->poses = samples;
      target->recorded = std::move(samples);
    }
    c.mode.space = pt.space;
    c.mode.kind = pt.kind == capture::PartKind::kJoint  ? capture::CaptureKind::kJoints
                  : pt.kind == capture::PartKind::kLimb ? capture::CaptureKind::kLimbs
                                                        : capture::CaptureKind::kHand;
  }
  for (const auto& t : c.tracks) {
    const auto& v = t.poses.empty() ? t.key_positions : t.poses;
    if (v.empty()) continue;
    c.t_start = std::min(c.t_start, v.front().t);
    c.t_stop = std::max(c.t_stop, v.back().t);
    c.frames = std::max(c.frames, v.size());
  }
  return c;
}

TrackSet tracksFromCapture(const capture::Capture& c, const std::string& source, double fps) {
  TrackSet set;
  set.width = c.width;
  set.height = c.height;
  set.source = source;
  set.frame = c.frame;
  set.camera = c.camera;
  for (const auto& tr : c.tracks) {
    PoseTrack t;
    t.name = capture::name(tr.part);
    t.part = tr.part;
    t.kind = tr.part.kind;
    t.space = c.mode.space;
    t.fps = fps;
    t.source = source;
    // merge poses and marked frames into one time-ordered sequence with gaps
    std::size_t a = 0, b = 0;
    while (a < tr.poses.size() || b < tr.marked.size()) {
      const bool takePose =
          b >= tr.marked.size() ||
          (a < tr.poses.size() && (tr.poses[a].t < tr.marked[b].t ||
                                   (tr.poses[a].t == tr.marked[b].t && tr.poses[a].frame <= tr.marked[b].frame)));
      if (takePose) {
        t.t.push_back(tr.poses[a].t);
        t.frame.push_back(tr.poses[a].frame);
        t.poses.emplace_back(tr.poses[a].pose);
        ++a;
      } else {
        t.t.push_back(tr.marked[b].t);
        t.frame.push_back(tr.marked[b].frame);
        t.poses.emplace_back(std::nullopt);
        ++b;
      }
    }
    if (!t.poses.empty()) set.tracks.push_back(t);
    if (!tr.key_positions.empty()) {
      PoseTrack k = t;
      k.name = t.name + " key positions";
      k.key_positions = true;
      k.what = "key positions";
      k.t.clear();
      k.frame.clear();
      k.poses.clear();
      for (const auto& s : tr.key_positions) {
        k.t.push_back(s.t);
        k.frame.push_back(s.frame);
        k.poses.emplace_back(s.pose);
      }
      set.tracks.push_back(std::move(k));
    }
  }
  return set;
}

TrackSet captureTracks(TrackSet read, const CaptureSettings& settings) {
  if (read.landmark_frames.empty()) {  // tracks already: the parts asked for, selected
    selectParts(read, settings.parts);
    return read;
  }
  TrackSet set = tracksFromLandmarks(read.landmark_frames, read.source, settings);
  set.notes.insert(set.notes.begin(), read.notes.begin(), read.notes.end());
  return set;
}

TrackSet readTracks(const std::filesystem::path& path, const ConvertOptions& o) {
  return tracksFromInput(readInput(path, o.format), o);
}

TrackSet tracksFromInput(InputText in, const ConvertOptions& o) {
  const FileFormat fmt = in.format;
  const std::string p = in.name;
  auto release = [&in] { std::string().swap(in.text); };  // parsed: memory for what is kept
  if (in.text.empty()) throw ParseError(p, 0, "", "empty input (no bytes read)");
  TrackSet set;
  switch (fmt) {
    case FileFormat::kPaperTable: {
      const PaperTable table = parsePaperTable(in.text, in.path);
      release();
      set = tracksFromPaperTable(table, o.width, o.height);
      break;
    }
    case FileFormat::kSeedTxt: {
      SeedOptions so;
      so.width = o.width;
      so.height = o.height;
      so.mode = o.seed_mode;
      const SeedFile seed = parseSeedTxt(in.text, p, so);
      release();
      set = tracksFromSeed(seed, o.width, o.height);
      set.source = p;
      break;
    }
    case FileFormat::kTrc: {
      TrcReadOptions ro;
      ro.px_per_m = o.px_per_m;
      ro.axes = o.axes;
      const TrcFile trc = parseTrc(in.text, p, ro);
      release();
      set = tracksFromTrc(trc);
      break;
    }
    case FileFormat::kSessionJson: {
      const Session session = parseSession(in.text, p);
      release();
      set = tracksFromSession(session);
      if (set.source.empty()) set.source = p;
      break;
    }
    case FileFormat::kLandmarksJsonl: {
      set.landmark_frames = parseLandmarksJsonl(in.text, p);
      release();
      if (set.landmark_frames.empty()) throw std::invalid_argument(p + ": no landmark frames");
      set.width = set.landmark_frames.front().width;
      set.height = set.landmark_frames.front().height;
      set.source = p;
      return set;
    }
    case FileFormat::kPoseCsv: {
      if (firstDataLineIs(in.text, kPointsCsvHeader)) {  // `capture --points`
        set = tracksFromPointsCsv(in.text, p);
        release();
        break;
      }
#ifdef DQM_IO_HAVE_POSE_CSV
      const PoseTable table = readPoseCsv(in);
      release();
      set = tracksFromPoseTable(table, p, isStdinName(in.path) ? "stdin" : in.path.stem().string());
      break;
#else
      throw std::invalid_argument(p + ": pose CSV reading is not built in this version");
#endif
    }
    case FileFormat::kVideo:
    case FileFormat::kImage:
    case FileFormat::kMot:
    case FileFormat::kBvh:
    case FileFormat::kGltf:
      throw std::invalid_argument(p + ": a " + toString(fmt) +
                                  " holds no poses; track it first (dqmotion run)");
    case FileFormat::kUnknown:
      throw ParseError(p, 1, "", "unrecognised file format (not a pose CSV, paper table, "
                                 "landmark JSONL, session JSON, seed .txt or TRC file; "
                                 "name it with --format)");
  }
  return set;
}

// ------------------------------------------------------------------ to files

Session sessionFromTracks(const TrackSet& set) {
  Session s;
  s.created_by = "dqmotion export";
  s.source.path = set.source;
  s.source.width = set.width;
  s.source.height = set.height;
  std::set<std::string> names;
  for (const auto& t : set.tracks) {
    SessionCapture c;
    c.name = t.name;
    for (int k = 2; !names.insert(c.name).second; ++k) c.name = t.name + " (" + std::to_string(k) + ")";
    c.part = t.partSlug();
    c.kind = t.kind;
    c.space = t.space;
    c.mode = t.key_positions ? "key-positions" : "continuous";
    c.fps = t.fps;
    c.source = t.source;
    c.metadata["what"] = t.what;
    if (t.motion) c.metadata["motion"] = "true";
    if (t.motion && t.t.empty() && t.u.size() == t.poses.size()) c.metadata["time"] = "none (t = u)";
    c.metadata["frame"] = std::string(capture::toString(set.frame));  // pixels (W) | camera (C)
    c.metadata["units"] = std::string(set.unit());
    if (set.camera) c.metadata["camera"] = capture::describe(*set.camera);
    for (std::size_t i = 0; i < t.poses.size(); ++i) {
      // a motion without times: t holds its u, said in the metadata (read back as no times)
      const bool tIsU = t.motion && t.t.empty() && t.u.size() == t.poses.size();
      const double ti = i < t.t.size() ? t.t[i]
                        : tIsU        ? t.u[i]
                                      : (t.fps > 0 ? static_cast<double>(i) / t.fps : static_cast<double>(i));
      const std::int64_t fi = i < t.frame.size() ? t.frame[i] : static_cast<std::int64_t>(i);
      if (t.key_positions) {
        if (!t.poses[i]) continue;
        c.key_positions.push_back({ti, fi, *t.poses[i]});
      } else {
        SessionSample sm;
        sm.t = ti;
        if (t.motion && i < t.u.size() && std::isfinite(t.u[i])) sm.u = t.u[i];
        sm.frame = fi;
        sm.pose = t.poses[i];
        sm.status = sm.pose ? "ok" : "missing pose";
        c.samples.push_back(sm);
      }
    }
    s.captures.push_back(std::move(c));
  }
  return s;
}

namespace {
/// What a track is, for the notes of what a format left out.
std::string roleOf(const PoseTrack& t) {
  return t.key_positions ? "key positions" : t.motion ? "a designed motion" : "captured";
}

/// The tracks one stream of frames holds (issue 13 item 5): the captured tracks when there are
/// any (key positions and designed motions ride along in sessions but have other lengths), else
/// the designed motions, else all (key positions). What is left out is added to `left`.
TrackSet continuousOnly(const TrackSet& in, std::vector<std::string>* left = nullptr) {
  TrackSet out = in;
  out.tracks.clear();
  auto takes = [](int pass, const PoseTrack& t) {
    return pass == 2 || (!t.key_positions && (pass == 1 || !t.motion));
  };
  int pass = 0;
  for (; pass < 3; ++pass)
    if (std::any_of(in.tracks.begin(), in.tracks.end(), [&](const PoseTrack& t) { return takes(pass, t); })) break;
  for (const auto& t : in.tracks) {
    if (takes(pass, t))
      out.tracks.push_back(t);
    else if (left)
      left->push_back("'" + t.name + "' (" + roleOf(t) + ")");
  }
  return out;
}

/// The tracks a TRC takes: continuousOnly's, less the limbs (not markers: their ends are joints),
/// and only those with the most common number of frames (a TRC row is one frame of every marker).
TrackSet trcTracks(const TrackSet& all, std::vector<std::string>* left = nullptr) {
  TrackSet set = continuousOnly(all, left);
  std::erase_if(set.tracks, [&](const PoseTrack& t) {
    if (t.kind != capture::PartKind::kLimb) return false;
    if (left) left->push_back("'" + t.name + "' (a limb: its ends are the joint markers)");
    return true;
  });
  std::map<std::size_t, std::size_t> lengths;  // frames -> tracks
  for (const auto& t : set.tracks) ++lengths[t.poses.size()];
  std::size_t n = 0, most = 0;
  for (const auto& t : set.tracks)  // the most common length; the first track's on a tie
    if (lengths[t.poses.size()] > most) most = lengths[t.poses.size()], n = t.poses.size();
  std::erase_if(set.tracks, [&](const PoseTrack& t) {
    if (t.poses.size() == n) return false;
    if (left)
      left->push_back("'" + t.name + "' (" + std::to_string(t.poses.size()) + " frames, the markers " +
                      std::to_string(n) + ")");
    return true;
  });
  return set;
}

/// The tracks a seed .txt takes: continuousOnly's, of one kind (the first track's: the seed file
/// holds joints, limbs or one hand), and of a hand only the first.
TrackSet seedTracks(const TrackSet& all, std::vector<std::string>* left = nullptr) {
  TrackSet set = continuousOnly(all, left);
  if (set.tracks.empty()) return set;
  const capture::PartKind kind = set.tracks.front().kind;
  const std::string firstName = set.tracks.front().name, kindName(capture::toString(kind));
  bool first = true;
  std::erase_if(set.tracks, [&](const PoseTrack& t) {
    const bool keep = t.kind == kind && (kind != capture::PartKind::kHand || std::exchange(first, false));
    if (!keep && left)
      left->push_back("'" + t.name + "' (" + (t.kind != kind ? "a " + std::string(capture::toString(t.kind)) +
                                                                   ": the file holds " + kindName + "s"
                                                              : std::string("a second hand: the file holds '") + firstName + "'") + ")");
    return !keep;
  });
  return set;
}
}  // namespace

std::vector<std::string> leftOutBy(const std::filesystem::path& out, const TrackSet& set) {
  std::vector<std::string> left;
  switch (outputFormatFromExtension(out)) {
    case FileFormat::kTrc:
      if (!(set.body_landmarks && !set.body_landmarks->points.empty())) (void)trcTracks(set, &left);
      break;
    case FileFormat::kSeedTxt: (void)seedTracks(set, &left); break;
    case FileFormat::kMot:
      if (!set.body_landmarks) (void)continuousOnly(set, &left);
      break;
    default: break;
  }
  return left;
}

namespace {
/// A marker name as MediaPipe and Pose2Sim spell them: snake_case ("right knee" -> "right_knee").
std::string snakeCase(const std::string& name) {
  std::string o = fileSlug(name);
  for (auto& c : o)
    if (c == '-') c = '_';
  return o;
}
}  // namespace

namespace {
/// What a TRC of `all` holds (the note's what=): the tracks trajectoriesFromTracks takes are the
/// continuous ones when there are any, else the key positions.
std::string trcWhat(const TrackSet& all) {
  if (all.body_landmarks && !all.body_landmarks->points.empty()) return "captured";
  const TrackSet set = continuousOnly(all);
  bool key = !set.tracks.empty(), motion = !set.tracks.empty();
  for (const auto& t : set.tracks) {
    key = key && t.key_positions;
    motion = motion && t.motion;
  }
  return key ? "key positions" : motion ? "motion" : "captured";
}
}  // namespace

TrcTrajectories trajectoriesFromTracks(const TrackSet& all) {
  TrcTrajectories d;
  if (all.body_landmarks && !all.body_landmarks->points.empty()) {
    // the 33 body landmarks under MediaPipe's names (issue 14 item 1)
    const LandmarkTable& lt = *all.body_landmarks;
    for (int i = 0; i < capture::pose::kCount; ++i) d.markers.emplace_back(capture::pose::name(i));
    d.times = lt.t;
    for (const auto& row : lt.points) d.positions.emplace_back(row.begin(), row.end());
    double fps = 0;
    for (const auto& t : all.tracks) fps = fps > 0 ? fps : t.fps;
    d.data_rate = fps;
    return d;
  }
  const TrackSet set = trcTracks(all);  // limbs are not markers: their end points are joints
  if (set.tracks.empty())
    throw std::invalid_argument("TRC: no joint or hand tracks to write (limbs are not markers: "
                                "export joints, e.g. --parts all-joints)");
  const std::size_t n = set.tracks.front().poses.size();
  for (const auto& t : set.tracks) {
    if (t.poses.size() != n)
      throw std::invalid_argument("TRC: every track needs the same number of frames ('" + t.name +
                                  "' has " + std::to_string(t.poses.size()) + ", '" +
                                  set.tracks.front().name + "' " + std::to_string(n) +
                                  "); pick parts with --parts");
    d.markers.push_back(snakeCase(t.name));
  }
  const PoseTrack& first = set.tracks.front();
  d.data_rate = first.fps;
  for (std::size_t k = 0; k < n; ++k) {
    d.times.push_back(k < first.t.size() ? first.t[k]
                                         : (first.fps > 0 ? static_cast<double>(k) / first.fps
                                                          : static_cast<double>(k) / 30.0));
    std::vector<std::optional<Vec3>> row;
    for (const auto& t : set.tracks)
      row.push_back(t.poses[k] ? std::optional<Vec3>(translation(safePose(*t.poses[k], "TRC export"))) : std::nullopt);
    d.positions.push_back(std::move(row));
  }
  return d;
}

SeedFile seedFileFromTracks(const TrackSet& all) {
  const TrackSet set = seedTracks(all);
  if (set.tracks.empty()) throw std::invalid_argument("seed .txt: no tracks to write");
  if (set.frame == capture::PoseFrame::kCamera)
    throw std::invalid_argument(
        "seed .txt holds the seed app's pixel frame W; these poses are metres in the camera frame C "
        "(capture with --frame pixels for a seed .txt)");
  SeedFile f;
  const capture::PartKind kind = set.tracks.front().kind;
  for (const auto& t : set.tracks)
    if (t.kind != kind)
      throw std::invalid_argument("seed .txt holds one kind of part; the input mixes " +
                                  std::string(capture::toString(kind)) + " and " +
                                  std::string(capture::toString(t.kind)) + " tracks: pick parts with --parts");
  bool planar = true, key = true;
  for (const auto& t : set.tracks) {
    planar = planar && t.space == capture::Space::kPlanar;
    key = key && t.key_positions;
  }
  f.mode = planar ? SeedMode::kPlanar : SeedMode::kSpatial;
  f.key_positions = key;
  if (kind == capture::PartKind::kHand) {
    if (set.tracks.size() != 1)
      throw std::invalid_argument("seed .txt holds one hand; the input has " +
                                  std::to_string(set.tracks.size()) + " tracks: pick one with --parts");
    f.kind = key ? SeedKind::kKeyPositionCapture : SeedKind::kContinuousMotion;
  } else {
    f.kind = kind == capture::PartKind::kJoint ? SeedKind::kJointMotion : SeedKind::kLimbMotion;
  }
  for (const auto& t : set.tracks) {
    SeedPart p;
    std::string n = t.name;
    if (kind != capture::PartKind::kHand) {
      const auto bp = t.part ? t.part : partFromText(t.name);
      if (!bp)
        throw std::invalid_argument("seed .txt needs the seed app's body-part names; '" + t.name +
                                    "' is not one");
      n = capture::name(*bp);
    }
    p.name = n;
    p.poses = t.presentPoses();
    f.parts.push_back(std::move(p));
  }
  return f;
}

LandmarkTable landmarksFromTracks(const TrackSet& all) {
  if (all.body_landmarks) return *all.body_landmarks;
  const TrackSet set = continuousOnly(all);
  LandmarkTable tab;
  if (set.tracks.empty()) return tab;
  const PoseTrack& first = set.tracks.front();
  const std::size_t n = first.poses.size();
  for (std::size_t k = 0; k < n; ++k) {
    tab.t.push_back(k < first.t.size() ? first.t[k] : (first.fps > 0 ? static_cast<double>(k) / first.fps : static_cast<double>(k) / 30.0));
    tab.frame.push_back(k < first.frame.size() ? first.frame[k] : static_cast<std::int64_t>(k));
  }
  tab.points.resize(n);
  for (const auto& t : set.tracks) {
    int index = -1;
    const std::string snake = snakeCase(t.name);
    for (int i = 0; i < capture::pose::kCount; ++i)
      if (capture::pose::name(i) == snake) index = i;
    if (index < 0 && t.kind == capture::PartKind::kJoint)
      if (const auto bp = t.part ? t.part : partFromText(t.name); bp && bp->kind == capture::PartKind::kJoint)
        index = capture::info(bp->joint()).landmark;
    if (index < 0) continue;
    if (t.poses.size() != n)
      throw std::invalid_argument("joint angles: every track needs the same number of frames ('" + t.name +
                                  "' has " + std::to_string(t.poses.size()) + ", '" + first.name + "' " +
                                  std::to_string(n) + ")");
    for (std::size_t k = 0; k < n; ++k)
      if (t.poses[k]) tab.points[k][static_cast<std::size_t>(index)] = translation(safePose(*t.poses[k], "joint angles"));
  }
  return tab;
}

MotTable jointAnglesFromTracks(const TrackSet& set, const std::vector<std::string>& names) {
  std::vector<capture::JointAngle> which;
  if (names.empty()) {
    for (const auto& i : capture::allJointAngles()) which.push_back(i.angle);
  } else {
    for (const auto& n : names) {
      const auto a = capture::parseJointAngle(n);
      if (!a) {
        std::string all;
        for (const auto& i : capture::allJointAngles()) all += (all.empty() ? "" : ", ") + std::string(i.name);
        throw std::invalid_argument("unknown joint angle '" + n + "' (the angles: " + all + ")");
      }
      which.push_back(*a);
    }
  }
  const LandmarkTable tab = landmarksFromTracks(set);
  // every landmark an angle needs must be there in some frame; else nothing is written
  std::array<bool, capture::pose::kCount> seen{};
  for (const auto& row : tab.points)
    for (std::size_t i = 0; i < row.size(); ++i) seen[i] = seen[i] || row[i].has_value();
  std::string missing;
  for (const auto a : which) {
    std::string lack;
    for (int l : capture::info(a).landmarks)
      if (!seen[static_cast<std::size_t>(l)]) lack += (lack.empty() ? "" : ", ") + std::string(capture::pose::name(l));
    if (!lack.empty()) missing += "\n  " + std::string(capture::info(a).name) + " needs " + lack;
  }
  if (tab.points.empty() || !missing.empty())
    throw std::invalid_argument(
        "joint angles (.mot): the input lacks landmarks the angles need (nothing written; a landmark "
        "file gives all 33, or pick angles with --angles):" +
        (missing.empty() ? std::string("\n  no frames") : missing));
  MotTable m;
  for (const auto a : which) m.labels.emplace_back(capture::info(a).name);
  m.times = tab.t;
  for (const auto& row : tab.points) {
    std::vector<std::optional<double>> r;
    for (const auto a : which) r.push_back(capture::jointAngle(a, row));
    m.rows.push_back(std::move(r));
  }
  m.note = "joint angles in degrees (docs/joint_angles.md) from the 33 body landmarks in frame " +
           std::string(set.frame == capture::PoseFrame::kCamera ? "C (metres)" : "W (pixels)") +
           "; NaN where a frame lacks a landmark" + (set.source.empty() ? std::string() : "; source " + set.source);
  for (auto& c : m.note)
    if (c == '\t' || c == '\n' || c == '\r' || c == '=') c = ' ';  // one key=value line
  return m;
}

std::vector<std::filesystem::path> outputPaths(const std::filesystem::path& out, const TrackSet& set) {
  if (outputFormatFromExtension(out) != FileFormat::kPoseCsv || set.tracks.size() <= 1) return {out};
  std::vector<std::filesystem::path> paths;
  for (const auto& t : set.tracks)
    paths.push_back(out.parent_path() / (out.stem().string() + "-" + fileSlug(t.name) + out.extension().string()));
  return paths;
}

std::vector<std::filesystem::path> writeTracks(const std::filesystem::path& out, const TrackSet& set,
                                               const ConvertOptions& o,
                                               std::vector<std::filesystem::path>* removed) {
  const FileFormat fmt = outputFormatFromExtension(out);
  if (set.tracks.empty() && !set.body_landmarks) throw std::invalid_argument("nothing to write: no tracks");
  switch (fmt) {
    case FileFormat::kSessionJson:
      writeSession(out, sessionFromTracks(set));
      return {out};
    case FileFormat::kTrc: {
      TrcWriteOptions w;
      w.units = o.units;
      w.px_per_m = o.px_per_m;
      w.axes = o.axes;
      w.metric = set.frame == capture::PoseFrame::kCamera;
      w.source = set.source;
      for (auto& c : w.source)
        if (c == '\t' || c == '\n' || c == '\r') c = ' ';
      w.what = trcWhat(set);
      writeTrc(out, trajectoriesFromTracks(set), w);
      return {out};
    }
    case FileFormat::kMot:
      writeMot(out, jointAnglesFromTracks(set, o.angles));
      return {out};
    case FileFormat::kGltf: {  // io/gltf.hpp
      GltfOptions g;
      g.px_per_m = o.px_per_m;
      g.binary = lowerExtension(out) != ".gltf";
      writeGltf(out, set, g);
      return {out};
    }
    case FileFormat::kSeedTxt: {
      SeedOptions so;
      so.width = set.width > 0 ? set.width : o.width;
      so.height = set.height > 0 ? set.height : o.height;
      writeSeedTxt(out, seedFileFromTracks(set), so);
      return {out};
    }
    case FileFormat::kPoseCsv: {
#ifdef DQM_IO_HAVE_POSE_CSV
      const auto paths = outputPaths(out, set);
      std::vector<std::string> texts;  // every part formatted (and checked) before any is written
      for (const auto& t : set.tracks) texts.push_back(formatTrackCsv(t, set, o.columns));
      AtomicFileSet files;
      for (std::size_t i = 0; i < paths.size(); ++i) {
        AtomicFile& f = files.add(paths[i]);
        f.stream() << texts[i];
      }
      PartsManifest manifest(out);  // an earlier write's parts that this one lacks go
      manifest.record(files, paths);
      files.commit();
      const auto gone = manifest.finish();
      if (removed) removed->insert(removed->end(), gone.begin(), gone.end());
      return paths;
#else
      throw std::invalid_argument("pose CSV writing is not built in this version");
#endif
    }
    default:
      throw std::invalid_argument("cannot write '" + out.string() +
                                  "': the extension must be .csv, .trc, .mot, .sto, .glb, .gltf, .txt or .json");
  }
}

}  // namespace dqm::io
