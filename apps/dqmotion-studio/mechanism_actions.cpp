// dqmotion-studio: the controller's part of the Mechanism section (issue 18 item 5): the script
// actions, the 3D view's linkage, and the session fields. The state is studio::Mechanism
// (mechanism.hpp); the ImGui section is mechanism_pane.cpp.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "controller.hpp"
#include "dqm/io/session.hpp"

namespace dqm::studio {

void Controller::synthesizeMechanism() {
  const capture::Track* t = activeTrackPtr();
  if (!t || t->key_positions.empty())
    throw std::invalid_argument("synthesize: the active track has no key positions");
  std::vector<DualQuaternion> keys;
  for (const auto& k : t->key_positions) keys.push_back(k.pose);
  mechanism.synthesize(keys, capture::name(t->part), units());
  message_ = "synthesized " + std::to_string(mechanism.candidates().size()) + " " +
             (mechanism.kind() == "spherical-four-bar" ? "spherical" : "planar") +
             " four-bar candidates from " + std::to_string(keys.size()) +
             " key positions: " + mechanism.summary();
}

void Controller::pickMechanism(std::size_t i) {
  if (mechanism.empty()) throw std::invalid_argument("mechanism-pick: synthesize first");
  mechanism.pick(i);
  message_ = "mechanism " + std::to_string(i + 1) + ": " + mechanism.summary();
}

bool Controller::runMechanismAction(const std::vector<std::string>& w) {
  const std::string& a = w[0];
  auto arg = [&](const char* what) -> const std::string& {
    if (w.size() < 2) throw std::invalid_argument(a + " needs " + what);
    return w[1];
  };
  auto number = [&](const std::string& s) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || !std::isfinite(v))
      throw std::invalid_argument(a + ": '" + s + "' is not a number");
    return v;
  };
  if (a == "synthesize") {
    synthesizeMechanism();
  } else if (a == "mechanism-pick") {
    const double n = number(arg("a candidate number (1 = the best)"));
    if (n < 1 || n != std::floor(n))
      throw std::invalid_argument("mechanism-pick: candidates are numbered from 1");
    pickMechanism(std::size_t(n) - 1);
  } else if (a == "mechanism-phase") {
    const double p = number(arg("a phase in [0, 1]"));
    if (!(p >= 0 && p <= 1)) throw std::invalid_argument("mechanism-phase: in [0, 1]");
    mechanism.phase = p;
  } else if (a == "mechanism-animate") {
    const std::string& v = arg("on or off");
    if (v != "on" && v != "off") throw std::invalid_argument("mechanism-animate: on or off");
    mechanism.animate = v == "on";
  } else if (a == "mechanism-clear") {
    mechanism.clear();
  } else {
    return false;
  }
  return true;
}

void Controller::addMechanismToScene(render::Scene& s) const {
  if (mechanism.empty()) return;
  for (auto& l : mechanism.lines()) s.lines.push_back(std::move(l));
  if (const auto T = mechanism.coupler()) {
    // the coupler's frame where the linkage has it now, and its path
    render::PoseLayer layer;
    layer.name = "mechanism coupler";
    layer.poses = {*T};
    layer.color = render::Rgb{214, 39, 40};
    layer.glyph = render::Glyph::kFrame;
    layer.glyph_scale = 1.5;
    layer.full_density = true;
    s.layers.push_back(std::move(layer));
    render::PoseLayer path;
    path.name = "mechanism coupler path";
    path.poses = mechanism.path();
    path.color = render::Rgb{214, 39, 40};
    path.glyph = render::Glyph::kNone;
    path.trajectory = true;
    path.glyphs = false;
    s.layers.push_back(std::move(path));
  }
}

std::optional<io::SessionMechanism> Controller::mechanismForSession(const io::Session& s) const {
  if (mechanism.empty()) return std::nullopt;
  // the session names a track's key positions "<part> key positions" (io::tracksFromCapture)
  std::string name;
  for (const std::string& n : {mechanism.capture() + " key positions", mechanism.capture()})
    if (name.empty() && s.findCapture(n)) name = n;
  if (name.empty()) return std::nullopt;
  io::SessionMechanism m;
  m.capture = name;
  m.kind = mechanism.kind();
  m.picked = int(mechanism.picked());
  if (mechanism.picked() < mechanism.candidates().size())
    m.type = mechanism.candidates()[mechanism.picked()].type;
  m.phase = std::clamp(mechanism.phase, 0.0, 1.0);
  m.animate = mechanism.animate;
  return m;
}

void Controller::restoreMechanism(const io::Session& s) {
  mechanism.clear();
  if (!s.mechanism || !capture_) return;
  const std::string opened = message_;
  restoreMechanismFrom(*s.mechanism);
  message_ = opened + "; " + message_;
}

void Controller::restoreMechanismFrom(const io::SessionMechanism& m) {
  for (std::size_t i = 0; i < capture_->tracks.size(); ++i) {
    const std::string part = capture::name(capture_->tracks[i].part);
    if (part != m.capture && part + " key positions" != m.capture) continue;
    const std::size_t keep = track_;
    track_ = i;
    try {
      synthesizeMechanism();
    } catch (const std::invalid_argument& e) {
      track_ = keep;
      message_ = std::string("the session's mechanism could not be synthesized again: ") + e.what();
      return;
    }
    const std::size_t n = mechanism.candidates().size();
    if (mechanism.kind() != m.kind)
      message_ =
          "the session's mechanism was a " + m.kind + "; these keys give a " + mechanism.kind();
    else if (std::size_t(m.picked) < n &&
             (m.type.empty() || mechanism.candidates()[std::size_t(m.picked)].type == m.type)) {
      mechanism.pick(std::size_t(m.picked));
      message_ = "mechanism " + std::to_string(m.picked + 1) + " restored: " + mechanism.summary();
    } else
      message_ = "the session's mechanism candidate " + std::to_string(m.picked + 1) +
                 " is not there any more; the best is shown";
    mechanism.phase = m.phase;
    mechanism.animate = m.animate;
    return;
  }
  message_ = "the session's mechanism refers to capture '" + m.capture + "', not found";
}

}  // namespace dqm::studio
