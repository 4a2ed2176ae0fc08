// dqmotion render: headless pictures (PNG), videos (MP4) and plots of motions (design §1.7, issue 6).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "command.hpp"
#include "dqm/io/atomic_file.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/io/input.hpp"
#include "paths.hpp"
#include "render_command.hpp"

#if DQM_HAVE_RENDER
#include "dqm/render/color.hpp"
#include "dqm/render/drawing.hpp"
#include "dqm/render/figure.hpp"
#include "dqm/render/plot.hpp"
#include "dqm/render/renderer.hpp"
#include "dqm/render/scene.hpp"
#if DQM_HAVE_MOTION
#include "dqm/io/design.hpp"
#include "dqm/motion/motion.hpp"
#endif
#if DQM_HAVE_CAPTURE
#include "dqm/capture/body_parts.hpp"
#endif
#endif

namespace dqm::cli {
#if DQM_HAVE_RENDER
namespace {

namespace fs = std::filesystem;
using render::Glyph;
using render::Rgb;

using capture::PartKind;  // the body part's kind (capture/body_parts.hpp, via render/color.hpp)

/// One sequence of poses read from an input file.
struct InputPart {
  std::string label;
  std::vector<DualQuaternion> poses;
  std::vector<double> t;  ///< seconds (or the motion parameter u); empty: pose index
  PartKind kind = PartKind::kHand;
  std::optional<Rgb> color;  ///< a color the file itself implies (body part, motion kind)
  bool isMotion = false;     ///< a designed motion (drawn with its trajectory)
  bool untimed = false;      ///< t holds the motion parameter u (the input had no times)
  std::string unit = "px";   ///< of the translations: px (frame W) or m (camera frame C)
};

/// What a chain of << into a temporary std::ostringstream made.
template <class Stream>
std::string streamed(Stream&& s) {
  return static_cast<std::ostringstream&>(s).str();
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Rgb colorOfMethod(const std::string& m);

/// The body part a track's name names, lower case: "Right Knee key positions" -> "right knee".
std::string partName(const std::string& label) {
  std::string name = lower(label);
  const std::string keys = " key positions";
  if (name.size() > keys.size() && name.compare(name.size() - keys.size(), keys.size(), keys) == 0)
    name.resize(name.size() - keys.size());
  return name;
}

/// The parts of one input's tracks; `name` labels a track without a name (a file's stem).
std::vector<InputPart> partsOf(const io::TrackSet& set, const std::string& name) {
  std::vector<InputPart> parts;
  for (const auto& track : set.tracks) {
    InputPart part;
    part.label = track.name.empty() ? name : track.name;
    part.kind = track.kind;
    for (std::size_t i = 0; i < track.poses.size(); ++i) {
      if (!track.poses[i]) continue;  // a gap: no pose at that frame
      part.poses.push_back(*track.poses[i]);
      if (i < track.t.size()) part.t.push_back(track.t[i]);
    }
    if (part.t.size() != part.poses.size()) part.t.clear();
    part.isMotion = track.motion;
    part.unit = std::string(set.unit());
    if (track.motion) {
      // "motion: bspline degree 3" -> the method's color
      const auto colon = track.what.find(':');
      std::string method = colon == std::string::npos ? track.what : track.what.substr(colon + 1);
      method = method.substr(method.find_first_not_of(' ') == std::string::npos ? 0 : method.find_first_not_of(' '));
      method = method.substr(0, method.find(' '));
      part.color = colorOfMethod(lower(method));
    } else if (part.kind != PartKind::kHand) {
      // "right knee" or "right knee key positions": the body part's color
      part.color = render::bodyPartColor(partName(track.name));
    }
    if (!part.poses.empty()) parts.push_back(std::move(part));
  }
  return parts;
}

std::vector<InputPart> readParts(const fs::path& path, io::FileFormat format, const CommandLog& log) {
  if (!io::isStdinName(path) && !fs::exists(path)) throw std::invalid_argument("no such file: " + path.string());
  // Every format io reads (pose CSV, paper table, seed .txt, TRC, session, landmark JSONL),
  // converted into W (design §3, §7); read once, so a pipe, a FIFO or - (stdin) works too.
  io::ConvertOptions co;
  co.format = format;
  const io::TrackSet set = io::captureTracks(io::readTracks(path, co));
  for (const auto& n : set.notes) log.note(text("dqmotion render: ", io::inputName(path), ": ", n));
  auto parts = partsOf(set, io::isStdinName(path) ? std::string("stdin") : path.stem().string());
  if (parts.empty()) throw std::invalid_argument(io::inputName(path) + ": no poses");
  return parts;
}

Rgb paletteColor(std::size_t i) {
  // The seed's motion colors in order, then a few more distinct ones.
  static const Rgb palette[] = {render::colors::kContinuous, render::colors::kBezier,
                                render::colors::kBSplineApprox, render::colors::kBSplineInterp,
                                render::colors::kScrew, render::colors::kLeastSquares,
                                Rgb{255, 0, 255}, Rgb{255, 140, 0}};
  return palette[i % (sizeof palette / sizeof palette[0])];
}

struct MotionRequest {
  std::string method;
  int degree = 3;
  std::string param = "uniform";
};

MotionRequest parseMotionRequest(const std::string& text) {
  // method[:degree[:parametrisation]] e.g. "bspline:3", "interpolate:3:centripetal", "fit:3:8"
  MotionRequest r;
  std::vector<std::string> f;
  std::stringstream ss(text);
  for (std::string s; std::getline(ss, s, ':');) f.push_back(s);
  if (f.empty() || f[0].empty()) throw std::invalid_argument("--motion: empty motion");
  r.method = lower(f[0]);
  if (f.size() > 1) {
    try {
      r.degree = std::stoi(f[1]);
    } catch (const std::exception&) {
      throw std::invalid_argument("--motion " + text + ": degree '" + f[1] + "' is not a number");
    }
  }
  if (f.size() > 2) r.param = lower(f[2]);
  return r;
}

Rgb colorOfMethod(const std::string& m) {
  if (m == "interpolate") return render::colors::kBSplineInterp;
  if (m == "fit") return render::colors::kLeastSquares;
  return render::motionColor(m);
}


std::pair<int, int> parseSize(const std::string& s) {
  const auto x = s.find('x');
  int w = 0, h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    w = std::stoi(s.substr(0, x));
    h = std::stoi(s.substr(x + 1));
  } catch (const std::exception&) {
    throw std::invalid_argument("--size '" + s + "': expected WxH, e.g. 640x480");
  }
  if (w < 16 || h < 16 || w > 8192 || h > 8192)
    throw std::invalid_argument("--size '" + s + "': each side must be 16..8192");
  return {w, h};
}

/// The limbs' lengths (W units) from the inputs themselves, by name: a limb's child joint is the
/// parent point of the limb that follows it (upper arm -> lower arm; spine -> the hips' midpoint;
/// body_parts.cpp's landmark pairs), the median over the rows both have (same time, or same row
/// when untimed). A limb whose child starts no limb (lower arm, lower leg) gets its upper limb's
/// length times the segment ratio of Winter, "Biomechanics and Motor Control of Human Movement"
/// (4th ed., 2009), fig. 4.1: forearm 0.146 H / upper arm 0.186 H, leg 0.246 H / thigh 0.245 H.
/// Limbs not found: absent (the renderer's default length).
std::map<std::string, double> limbLengths(const std::vector<InputPart>& inputs) {
  std::map<std::string, double> out;
#if DQM_HAVE_CAPTURE
  std::map<std::string, const InputPart*> byName;
  for (const auto& p : inputs)
    if (p.kind == PartKind::kLimb && !p.isMotion) byName.emplace(partName(p.label), &p);
  // The limb whose parent point is landmark k on its own (both of its parent pair are k).
  auto startingAt = [&](int k) -> const InputPart* {
    for (const auto& l : capture::allLimbs())
      if (l.parent[0] == k && l.parent[1] == k) {
        const auto it = byName.find(std::string(l.name));
        return it == byName.end() ? nullptr : it->second;
      }
    return nullptr;
  };
  auto rowOf = [](const InputPart& a, std::size_t i, const InputPart& b) -> std::optional<std::size_t> {
    if (!a.t.empty() && !b.t.empty()) {
      const auto it = std::lower_bound(b.t.begin(), b.t.end(), a.t[i]);
      if (it != b.t.end() && *it == a.t[i]) return static_cast<std::size_t>(it - b.t.begin());
      return std::nullopt;
    }
    if (a.poses.size() == b.poses.size()) return i;
    return std::nullopt;
  };
  for (const auto& l : capture::allLimbs()) {
    const auto it = byName.find(std::string(l.name));
    if (it == byName.end()) continue;
    const InputPart& limb = *it->second;
    const InputPart* c0 = startingAt(l.child[0]);
    const InputPart* c1 = startingAt(l.child[1]);
    if (!c0 || !c1) continue;
    std::vector<double> len;
    for (std::size_t i = 0; i < limb.poses.size(); ++i) {
      const auto i0 = rowOf(limb, i, *c0), i1 = rowOf(limb, i, *c1);
      if (!i0 || !i1) continue;
      const Vec3 child = 0.5 * (rigidFromDualQuat(c0->poses[*i0]).d + rigidFromDualQuat(c1->poses[*i1]).d);
      len.push_back((child - rigidFromDualQuat(limb.poses[i]).d).norm());
    }
    if (len.empty()) continue;
    std::nth_element(len.begin(), len.begin() + static_cast<std::ptrdiff_t>(len.size() / 2), len.end());
    if (len[len.size() / 2] > 0) out[lower(std::string(l.name))] = len[len.size() / 2];
  }
  const std::pair<const char*, const char*> lowerOf[] = {{"right lower arm", "right upper arm"},
                                                         {"left lower arm", "left upper arm"},
                                                         {"right lower leg", "right upper leg"},
                                                         {"left lower leg", "left upper leg"}};
  for (const auto& [lo, up] : lowerOf) {
    const auto u = out.find(up);
    if (out.count(lo) || u == out.end()) continue;
    out[lo] = u->second * (std::string(lo).find("arm") != std::string::npos ? 0.146 / 0.186 : 0.246 / 0.245);
  }
#else
  (void)inputs;
#endif
  return out;
}

/// Body context for limb pictures: every input limb at its middle row as a faint line from its
/// parent point along R (0, -1, 0) for its length (design §3 limb pose), drawn behind the limbs.
std::optional<render::LineLayer> bodyContext(const std::vector<InputPart>& inputs,
                                             const std::map<std::string, double>& lengths, bool white) {
  render::LineLayer skeleton;
  skeleton.strip = false;
  skeleton.color = white ? Rgb{185, 185, 185} : Rgb{95, 95, 95};
  for (const auto& p : inputs) {
    if (p.kind != PartKind::kLimb || p.isMotion || p.poses.empty()) continue;
    const auto len = lengths.find(partName(p.label));
    if (len == lengths.end()) continue;
    const RigidTransform T = rigidFromDualQuat(p.poses[p.poses.size() / 2]);
    skeleton.points.push_back(T.d);
    skeleton.points.push_back(T.d + T.R * Vec3(0, -len->second, 0));
  }
  if (skeleton.points.size() < 4) return std::nullopt;  // one limb is no body
  return skeleton;
}

/// A layer per input part, plus the designed motions of each part.
struct Built {
  render::Scene scene;
  std::vector<InputPart> parts;  // including designed motions, as plotted
};

Built build(const RenderOptions& o, const CommandLog& log) {
  Built b;
  std::vector<InputPart> inputs;
  for (const auto& in : o.inputs)
    for (auto& p : readParts(in, io::formatFromName(o.format), log)) inputs.push_back(std::move(p));
  for (const auto& [name, set] : o.sets) {
    auto parts = partsOf(set, name);
    if (parts.empty()) throw std::invalid_argument(name + ": no poses");
    for (auto& p : parts) inputs.push_back(std::move(p));
  }
  if (inputs.empty()) throw std::invalid_argument("no poses in the inputs");
  std::vector<MotionRequest> requests;
  for (const auto& m : o.motions) requests.push_back(parseMotionRequest(m));
#if !DQM_HAVE_MOTION
  if (!requests.empty()) throw std::runtime_error("--motion: this build has no motion library");
#endif
  std::size_t colorIndex = 0;
  const auto lengths = limbLengths(inputs);
  if (auto skeleton = bodyContext(inputs, lengths, o.white)) b.scene.lines.push_back(std::move(*skeleton));
  for (const auto& part : inputs) {
    render::PoseLayer layer;
    layer.name = part.label;
    layer.poses = render::toRigid(part.poses);
    const bool asKeys = o.keys || !requests.empty();
    layer.color = part.color ? *part.color
                  : asKeys   ? (o.white ? render::colors::kKeyPositionsOnWhite
                                        : render::colors::kKeyPositions)
                             : paletteColor(colorIndex++);
    switch (part.kind) {
      case PartKind::kHand:
        layer.glyph = o.object ? (o.frames ? Glyph::kFrameAndObject : Glyph::kObject) : Glyph::kFrame;
        break;
      case PartKind::kLimb: {
        layer.glyph = Glyph::kCylinder;
        const auto len = lengths.find(partName(part.label));
        if (len != lengths.end()) layer.limb_length = len->second;
        break;
      }
      case PartKind::kJoint: layer.glyph = Glyph::kPoint; break;
    }
    if (o.frames && part.kind != PartKind::kHand) layer.glyph = Glyph::kFrame;
    layer.trajectory = o.trajectory || part.isMotion;
    b.scene.layers.push_back(layer);
    b.parts.push_back(part);
#if DQM_HAVE_MOTION
    for (const auto& r : requests) {
      motion::MotionSpec spec;
      spec.method = motion::parseMethod(r.method);
      spec.degree = r.degree;
      spec.samples = static_cast<std::size_t>(o.samples);
      spec.clamp_degree = true;
      if (spec.method == motion::Method::kFit) {
        spec.fit_controls = std::min<std::size_t>(part.poses.size(),
                                                  static_cast<std::size_t>(std::max(2, r.degree + 1)));
        if (r.param != "uniform") {
          try {
            spec.fit_controls = static_cast<std::size_t>(std::stoul(r.param));
          } catch (const std::exception&) {
            throw std::invalid_argument("--motion fit:DEGREE:CONTROLS: '" + r.param + "'");
          }
        }
      } else if (r.param == "chord") {
        spec.param = motion::Parametrization::kChord;
      } else if (r.param == "centripetal") {
        spec.param = motion::Parametrization::kCentripetal;
      } else if (r.param != "uniform") {
        throw std::invalid_argument("--motion: unknown parametrisation '" + r.param + "'");
      }
      // The one design step (io/design.hpp): joints on their points, the rest on their poses.
      // Timed input (seconds, non-decreasing): the motion carries its map u <-> t and is sampled
      // evenly over the input's time span, so captured and designed curves share the t axis (a
      // fit is split at gaps: a NaN time between pieces breaks the plotted line). Untimed: at
      // u = k/(N-1), and t holds u.
      io::PoseTrack in;
      in.name = part.label;
      in.kind = part.kind;
      for (const auto& q : part.poses) in.poses.emplace_back(q);
      in.t = part.t;
      const bool timed = !io::poseTimes(in).empty() && part.t.size() > 1;
      io::DesignRequest request;
      request.spec = spec;
      request.samples = static_cast<std::size_t>(o.samples);
      request.sampling = timed ? io::Sampling::kEvenInTime : io::Sampling::kEvenInU;
      request.timed = timed;
      const io::TrackDesign des = io::designTrack(in, request);
      for (const auto& note : des.info.notes)
        log.note(text("dqmotion render: ", part.label, " ", r.method, ": ", note));
      InputPart designed;
      // "right knee bezier" (not "right knee key positions bezier")
      const std::string keysSuffix = " key positions";
      std::string base = part.label;
      if (base.size() > keysSuffix.size() && lower(base).compare(base.size() - keysSuffix.size(), keysSuffix.size(), keysSuffix) == 0)
        base.resize(base.size() - keysSuffix.size());
      designed.label = base + " " + io::motionLegend(spec.method, des.info.degree);
      designed.kind = part.kind;
      designed.isMotion = true;
      designed.color = colorOfMethod(r.method);
      if (timed) {
        bool gap = false;  // a gap between a fit's pieces: a repeated pose at NaN t breaks the line
        for (std::size_t k = 0; k < des.track.poses.size(); ++k) {
          const auto& q = des.track.poses[k];
          if (!q) {
            gap = true;
            continue;
          }
          const bool newPiece = k > 0 && des.track.u[k] < des.track.u[k - 1];
          if ((gap || newPiece) && !designed.poses.empty()) {
            designed.poses.push_back(designed.poses.back());
            designed.t.push_back(std::nan(""));
          }
          gap = false;
          designed.poses.push_back(*q);
          designed.t.push_back(des.track.t[k]);
        }
      } else {
        for (const auto& q : des.track.poses) designed.poses.push_back(*q);
        designed.t = des.track.u;
        designed.untimed = true;
      }
      render::PoseLayer ml = layer;
      ml.name = designed.label;
      ml.poses = render::toRigid(designed.poses);
      ml.color = *designed.color;
      ml.trajectory = true;
      ml.tint_frames = true;  // tell overlaid motions apart by color (key positions keep axes)
      b.scene.layers.push_back(ml);
      b.parts.push_back(std::move(designed));
    }
#endif
  }
  if (inputs.size() == 1) {
    // One input: its name is the title; the legend says what each layer is ("key positions",
    // "bezier", "bspline p=3") instead of repeating the name.
    const std::string prefix = inputs.front().label + " ";
    for (std::size_t i = 0; i < b.parts.size(); ++i) {
      std::string& label = b.parts[i].label;
      if (b.parts[i].isMotion && label.rfind(prefix, 0) == 0) label = label.substr(prefix.size());
      else if (i == 0 && (o.keys || !requests.empty())) label = "key positions";
      b.scene.layers[i].name = label;
    }
  }
  b.scene.white_background = o.white;  // --background (white by default: figures for papers)
  b.scene.density = std::clamp(o.density, 1.0, 100.0) / 100.0;
  b.scene.object_size = std::clamp(o.object_size, 1.0, 100.0) / 100.0;
  // Key positions are drawn at full density (they are few); density thins designed motions.
  return b;
}

/// The picture's title: --title, or the inputs' names.
std::string figureTitle(const RenderOptions& o) {
  if (!o.title.empty()) return o.title;
  std::string t;
  for (const auto& in : o.inputs)
    t += (t.empty() ? "" : ", ") + (io::isStdinName(in) ? std::string("stdin") : fs::path(in).stem().string());
  if (o.inputs.size() > 2) {  // many parts of one capture: its folder's name and how many
    const fs::path dir = fs::absolute(o.inputs.front()).parent_path();
    t = dir.filename().string() + " (" + std::to_string(o.inputs.size()) + " inputs)";
  }
  for (const auto& s : o.sets) t += (t.empty() ? "" : ", ") + s.first;
  return t;
}

/// Writes the PNG and/or the SVG of a figure: `out` ends in .png (its .svg beside it when svg) or
/// .svg; each to a temporary renamed over its name when whole.
void writeFigure(const fs::path& out, bool svg, const std::function<render::Image()>& png,
                 const std::function<render::Drawing()>& vector) {
  const std::string ext = lower(out.extension().string());
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  if (ext == ".png") {
    io::AtomicFile f(out);
    render::writePng(png(), f.tempPath());
    f.commit();
  }
  if (ext == ".svg" || svg) {
    fs::path s = out;
    s.replace_extension(".svg");
    io::writeFileAtomically(s, render::toSvg(vector()));
  }
}

int renderPlotFile(const RenderOptions& o, const Built& b, int w, int h, const CommandLog& log) {
  // One panel per coordinate (x, y, z; or the rotation angle), one line per input / motion in its
  // color: captured data and key positions dashed, designed motions solid; one legend panel at
  // the right listing every series (in columns when many).
  const int panels = o.angles ? 1 : 3;
  const char* names[3] = {"x", "y", "z"};
  bool anyTime = false, anyU = false;
  // Without times and without designed motions, x is the row; otherwise untimed inputs are spread
  // over [0, 1] like the motion parameter u of designed motions (design §4).
  bool anyMotion = false, anyTimed = false;
  for (const auto& part : b.parts) {
    anyMotion = anyMotion || part.isMotion;
    anyTimed = anyTimed || (!part.t.empty() && !part.untimed);
  }
  const bool byRow = !anyMotion && !anyTimed;
  const bool white = o.white;
  std::vector<render::Plot> plots(static_cast<std::size_t>(panels));
  const std::string unit = b.parts.empty() ? "px" : b.parts.front().unit;
  for (int k = 0; k < panels; ++k) {
    auto& plot = plots[static_cast<std::size_t>(k)];
    plot.height = std::max(h / panels, 200);
    plot.white_background = white;
    plot.legend = false;
    plot.title = o.angles ? "rotation angle" : std::string("position ") + names[k];
    plot.ylabel = o.angles ? "angle (deg)" : std::string(names[k]) + " (" + unit + (unit == "m" ? ", frame C)" : ", frame W)");
  }
  std::vector<render::LegendEntry> legend;
  std::size_t idx = 0;
  for (const auto& part : b.parts) {
    std::vector<double> t = part.t;
    if (t.empty()) {
      for (std::size_t k = 0; k < part.poses.size(); ++k)
        t.push_back(byRow ? double(k) : part.poses.size() > 1 ? double(k) / double(part.poses.size() - 1) : 0.0);
      anyU = anyU || !byRow;
    } else {
      (part.untimed ? anyU : anyTime) = true;
    }
    const auto series = render::poseSeries(render::toRigid(part.poses), t, part.label, o.angles);
    Rgb color = part.color ? *part.color : paletteColor(idx);
    if (color == render::colors::kKeyPositions || color == render::colors::kWhite ||
        (white && color == render::colors::kKeyPositionsOnWhite))
      color = Rgb{90, 90, 90};
    ++idx;
    legend.push_back({part.label, color, !part.isMotion});
    for (int k = 0; k < panels; ++k) {
      auto s = series[static_cast<std::size_t>(o.angles ? 3 : k)];
      s.label = part.label;
      s.color = color;
      s.dashed = !part.isMotion;
      plots[static_cast<std::size_t>(k)].series.push_back(std::move(s));
    }
  }
  // The legend panel first: the panels take the width it leaves (the figure is --size wide).
  const render::Rgb fg = white ? render::colors::kBlack : render::colors::kWhite;
  const int panelHeight = std::max(h / panels, 200);
  const render::Drawing legendDrawing = render::legendPanel(
      legend, panelHeight * panels, fg, white ? render::colors::kWhite : render::colors::kBlack,
      "dashed: data, solid: motions");
  std::vector<render::Drawing> drawings;
  for (auto& plot : plots) {
    plot.width = std::max(320, w - legendDrawing.width);
    plot.xlabel = byRow ? "row (no times)"
                  : anyTime && !anyU ? "t (s)"
                  : anyTime ? "t (s); inputs without times over [0,1]"
                            : "motion parameter u (no times)";
    drawings.push_back(render::plotDrawing(plot));
  }
  const render::Drawing figure = render::besideDrawings(render::stackDrawings(drawings), legendDrawing);
  writeFigure(o.output, o.svg, [&] { return render::rasterize(figure); }, [&] { return figure; });
  log.said(streamed(std::ostringstream() << "wrote " << o.output << (o.svg ? " and its .svg" : "") << " (" << panels << " panels, "
            << b.parts.size() << " series each, " << figure.width << "x" << figure.height << ")"));
  return kOk;
}

}  // namespace

int renderFigure(const RenderOptions& o, const CommandLog& log) {
  const auto [w, h] = parseSize(o.size);
  const auto view = render::parseView(o.view);
  if (!view) throw std::invalid_argument("--view '" + o.view + "': use front, side, top or iso");
  const std::string ext = lower(fs::path(o.output).extension().string());
  if (ext != ".png" && ext != ".svg" && ext != ".mp4")
    throw std::invalid_argument("-o " + o.output + ": the output must end in .png, .svg or .mp4");
  if (o.plot && ext == ".mp4") throw std::invalid_argument("--plot writes a .png or .svg");
  if (o.svg && ext != ".png") throw std::invalid_argument("--svg: writes OUT.svg beside -o OUT.png");
  std::vector<NamedPath> inputs;
  for (const auto& in : o.inputs) inputs.push_back({"input", in});
  std::vector<NamedPath> outputs = {{"-o", o.output}};
  if (o.svg) outputs.push_back({"--svg", fs::path(o.output).replace_extension(".svg").string()});
  if (int rc = checkPaths("render", inputs, outputs)) return rc;
  Built b = build(o, log);
  if (o.plot) return renderPlotFile(o, b, w, h, log);

  // A figure: grid behind the scene, title, legend, scale bar and axes around the 3D view; the
  // camera framed on everything drawn (glyphs included), so nothing is clipped at the edge.
  render::FigureOptions fo;
  fo.title = figureTitle(o);
  fo.unit = b.parts.empty() ? "px" : b.parts.front().unit;
  fo.grid = !o.no_grid && !o.bare;
  if (o.bare) {
    fo.title.clear();
    fo.legend = fo.scale_bar = fo.axes = false;
  }
  if (fo.grid) render::addGrid(b.scene, *view);
  const render::FigureLayout layout = render::figureLayout(b.scene, fo, w, h);
  render::OrbitCamera camera;
  render::frameTightly(camera, render::drawnBounds(b.scene), *view, layout.view_w, layout.view_h);
  if (ext == ".svg") {  // vector only: no GL needed
    writeFigure(o.output, false, {}, [&] { return render::figureDrawing(b.scene, camera, layout, fo); });
    log.said(streamed(std::ostringstream() << "wrote " << o.output << " (" << w << "x" << h << ", " << b.scene.layers.size() << " layers)"));
    return kOk;
  }
  render::OffscreenRenderer renderer;
  if (fs::path(o.output).has_parent_path()) fs::create_directories(fs::path(o.output).parent_path());
  if (ext == ".png") {
    writeFigure(o.output, o.svg,
                [&] {
                  return render::figureImage(renderer.render(b.scene, camera, layout.view_w, layout.view_h),
                                             b.scene, camera, layout, fo);
                },
                [&] { return render::figureDrawing(b.scene, camera, layout, fo); });
    log.said(streamed(std::ostringstream() << "wrote " << o.output << (o.svg ? " and its .svg" : "") << " (" << w << "x" << h << ", "
              << renderer.lastStats().instances << " glyphs, " << b.scene.layers.size() << " layers)"));
    return kOk;
  }
  // Video: the motions grow pose by pose; the current pose is highlighted.
  std::size_t longest = 0, longestLayer = 0;
  for (std::size_t i = 0; i < b.scene.layers.size(); ++i)
    if (b.scene.layers[i].poses.size() > longest) {
      longest = b.scene.layers[i].poses.size();
      longestLayer = i;
    }
  const auto steps = render::densityIndices(longest, std::min(1.0, 300.0 / double(longest)));
  // H.264 (render::VideoWriter), written to a temporary renamed over OUT by close(); the codec
  // fallback and odd-size padding are said on stderr.
  render::VideoWriterOptions vo;
  vo.on_note = [&log](const std::string& s) { log.warn("dqmotion render: warning: " + s); };
  render::VideoFile video(o.output, w, h, o.fps, std::move(vo));
  Progress progress("render", static_cast<long>(steps.size()));
  for (std::size_t s = 0; s < steps.size(); ++s) {
    render::Scene frame = b.scene;
    const double fraction = longest > 1 ? double(steps[s]) / double(longest - 1) : 1.0;
    for (auto& layer : frame.layers) {
      const auto n = static_cast<std::size_t>(std::lround(fraction * double(layer.poses.size() - 1))) + 1;
      layer.poses.resize(std::min(layer.poses.size(), n));
    }
    frame.selected = render::Scene::Selection{longestLayer, frame.layers[longestLayer].poses.size() - 1};
    video.write(render::figureImage(renderer.render(frame, camera, layout.view_w, layout.view_h), frame, camera,
                                    layout, fo));
    progress.update(static_cast<long>(s + 1));
  }
  progress.finish();
  const render::VideoResult written = video.close();
  log.said(streamed(std::ostringstream() << "wrote " << o.output << " (" << written.frames << " frames, " << w << "x" << h
            << ", " << o.fps << " fps, " << render::toString(written.codec) << ")"));
  return kOk;
}

namespace {

Registrar reg_render(
    "render",
    "Render motions to PNG/SVG/MP4 figures headlessly (EGL), or plot them.\n"
    "  example: dqmotion render table_3_1_planar.csv --motion bspline:3 --motion bezier "
    "--trajectory -o fig.png",
    60, [](CLI::App& app) -> Handler {
      auto o = std::make_shared<RenderOptions>();
      auto background = std::make_shared<std::string>("white");
      app.add_option("inputs", o->inputs,
                     "pose files: pose CSV (captures, key positions, motions), paper tables, "
                     "seed .txt, TRC, sessions, landmark JSONL; - = standard input (read once)")
          ->required();  // a missing one is bad input (exit 2), said by readParts
      app.add_option("--format", o->format, "format of the inputs (default: recognised from each one's content)")
          ->check(CLI::IsMember({"auto", "csv", "paper-table", "jsonl", "json", "txt", "trc"}))
          ->capture_default_str();
      app.add_option("-o,--output", o->output, "OUT.png, OUT.svg (vector graphics) or OUT.mp4")->required();
      app.add_option("--view", o->view, "front | side | top | iso")->capture_default_str();
      app.add_option("--size", o->size, "picture size WxH")->capture_default_str();
      app.add_flag("--frames", o->frames, "draw coordinate frames (x blue, y green, z purple)");
      app.add_flag("--object", o->object, "draw the hand object at the hand poses");
      app.add_flag("--trajectory", o->trajectory, "draw trajectories through the translations");
      app.add_option("--background", *background, "white | black")
          ->check(CLI::IsMember({"white", "black"}))
          ->capture_default_str();
      app.add_flag("--white", o->white, "white background (the default; kept for old scripts)");
      app.add_option("--title", o->title, "the figure's title (default: the inputs' names)");
      app.add_flag("--svg", o->svg, "with -o OUT.png: also write OUT.svg, the same figure as vector graphics");
      app.add_flag("--no-grid", o->no_grid, "3D views: no grid behind the scene");
      app.add_flag("--bare", o->bare, "3D views: only the view, framed on the scene (no title, legend, grid, "
                                      "scale bar or axes)");
      app.add_flag("--keys", o->keys, "draw the inputs as key positions (white / black)");
      app.add_option("--density", o->density, "percent of poses drawn as glyphs (1-100)")
          ->check(CLI::Range(1.0, 100.0))
          ->capture_default_str();
      app.add_option("--object-size", o->object_size, "glyph size in percent (1-100)")
          ->check(CLI::Range(1.0, 100.0))
          ->capture_default_str();
      app.add_option("--motion", o->motions,
                     "design and overlay a motion from each input's poses as key positions: "
                     "screw | bezier | bspline[:DEG] | interpolate[:DEG[:uniform|chord|centripetal]] "
                     "| fit[:DEG[:CONTROLS]] (repeatable)");
      app.add_option("--samples", o->samples, "samples per designed motion")
          ->check(CLI::Range(2, 1000000))
          ->capture_default_str();
      app.add_option("--fps", o->fps, "video frame rate")->check(CLI::Range(1.0, 240.0))->capture_default_str();
      app.add_flag("--plot", o->plot, "write a plot of coordinates over time instead of a 3D view");
      app.add_flag("--angles", o->angles, "with --plot: plot rotation angles (limb angles)");
      return [o, background] {
        o->white = *background == "white";
        return renderFigure(*o, CommandLog::console());
      };
    });

}  // namespace
#endif
}  // namespace dqm::cli
