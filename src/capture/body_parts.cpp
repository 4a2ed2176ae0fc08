// Joint and limb tables: names and colors from docs/seed_app.md, landmarks from design §3.
#include "dqm/capture/body_parts.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "dqm/capture/landmarks.hpp"

namespace dqm::capture {

namespace {
using namespace pose;

constexpr std::array<JointInfo, kJointCount> kJoints{{
    {Joint::kHead, "head", "head", kNose, {102, 0, 102}},
    {Joint::kRightShoulder, "right shoulder", "right-shoulder", kRightShoulder, {255, 140, 0}},
    {Joint::kRightElbow, "right elbow", "right-elbow", kRightElbow, {128, 128, 0}},
    {Joint::kRightWrist, "right wrist", "right-wrist", kRightWrist, {255, 20, 147}},
    {Joint::kLeftShoulder, "left shoulder", "left-shoulder", kLeftShoulder, {85, 107, 47}},
    {Joint::kLeftElbow, "left elbow", "left-elbow", kLeftElbow, {0, 255, 0}},
    {Joint::kLeftWrist, "left wrist", "left-wrist", kLeftWrist, {0, 250, 154}},
    {Joint::kRightHip, "right hip", "right-hip", kRightHip, {0, 0, 255}},
    {Joint::kRightKnee, "right knee", "right-knee", kRightKnee, {138, 43, 226}},
    {Joint::kRightAnkle, "right ankle", "right-ankle", kRightAnkle, {106, 90, 205}},
    {Joint::kLeftHip, "left hip", "left-hip", kLeftHip, {255, 0, 0}},
    {Joint::kLeftKnee, "left knee", "left-knee", kLeftKnee, {244, 164, 96}},
    {Joint::kLeftAnkle, "left ankle", "left-ankle", kLeftAnkle, {112, 128, 144}},
}};

// design §3: spine mid-shoulder -> mid-hip; arms 12->14->16, 11->13->15; legs 24->26->28, 23->25->27.
constexpr std::array<LimbInfo, kLimbCount> kLimbs{{
    {Limb::kSpine, "spine", "spine", {kLeftShoulder, kRightShoulder}, {kLeftHip, kRightHip},
     {128, 0, 0}},
    {Limb::kRightUpperArm, "right upper arm", "right-upper-arm", {kRightShoulder, kRightShoulder},
     {kRightElbow, kRightElbow}, {0, 0, 255}},
    {Limb::kRightLowerArm, "right lower arm", "right-lower-arm", {kRightElbow, kRightElbow},
     {kRightWrist, kRightWrist}, {0, 255, 255}},
    {Limb::kLeftUpperArm, "left upper arm", "left-upper-arm", {kLeftShoulder, kLeftShoulder},
     {kLeftElbow, kLeftElbow}, {139, 0, 139}},
    {Limb::kLeftLowerArm, "left lower arm", "left-lower-arm", {kLeftElbow, kLeftElbow},
     {kLeftWrist, kLeftWrist}, {255, 0, 255}},
    {Limb::kRightUpperLeg, "right upper leg", "right-upper-leg", {kRightHip, kRightHip},
     {kRightKnee, kRightKnee}, {139, 69, 19}},
    {Limb::kRightLowerLeg, "right lower leg", "right-lower-leg", {kRightKnee, kRightKnee},
     {kRightAnkle, kRightAnkle}, {204, 0, 102}},
    {Limb::kLeftUpperLeg, "left upper leg", "left-upper-leg", {kLeftHip, kLeftHip},
     {kLeftKnee, kLeftKnee}, {255, 69, 0}},
    {Limb::kLeftLowerLeg, "left lower leg", "left-lower-leg", {kLeftKnee, kLeftKnee},
     {kLeftAnkle, kLeftAnkle}, {128, 128, 128}},
}};

std::string normalise(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == ' ' || c == '_') c = '-';
    else c = static_cast<char>(std::tolower(u));
    out.push_back(c);
  }
  // trim '-' (from surrounding spaces) at both ends
  const auto b = out.find_first_not_of('-');
  if (b == std::string::npos) return {};
  const auto e = out.find_last_not_of('-');
  return out.substr(b, e - b + 1);
}

// The seed's words for the limbs (math §5.4.2: arm, forearm, femur, tibia).
std::string applyAliases(std::string s) {
  struct Alias {
    std::string_view from, to;
  };
  static constexpr Alias kAliases[] = {
      {"forearm", "lower-arm"}, {"arm", "upper-arm"},   {"femur", "upper-leg"},
      {"thigh", "upper-leg"},   {"tibia", "lower-leg"}, {"shin", "lower-leg"},
  };
  for (const auto& a : kAliases) {
    for (std::string_view side : {"right-", "left-"}) {
      if (s.size() == side.size() + a.from.size() && s.starts_with(side) &&
          std::string_view(s).substr(side.size()) == a.from)
        return std::string(side) + std::string(a.to);
    }
  }
  return s;
}
}  // namespace

const JointInfo& info(Joint j) { return kJoints.at(static_cast<std::size_t>(j)); }
const LimbInfo& info(Limb l) { return kLimbs.at(static_cast<std::size_t>(l)); }
const std::array<JointInfo, kJointCount>& allJoints() { return kJoints; }
const std::array<LimbInfo, kLimbCount>& allLimbs() { return kLimbs; }
std::string_view name(Hand h) { return h == Hand::kRight ? "right hand" : "left hand"; }
std::string_view slug(Hand h) { return h == Hand::kRight ? "right" : "left"; }

std::string_view toString(PartKind k) {
  switch (k) {
    case PartKind::kHand: return "hand";
    case PartKind::kJoint: return "joint";
    case PartKind::kLimb: return "limb";
  }
  return "hand";
}

std::optional<PartKind> partKindFromString(std::string_view s) {
  if (s == "hand" || s == "hands") return PartKind::kHand;
  if (s == "joint" || s == "joints") return PartKind::kJoint;
  if (s == "limb" || s == "limbs") return PartKind::kLimb;
  return std::nullopt;
}

std::string name(const BodyPart& p) {
  switch (p.kind) {
    case PartKind::kHand: return std::string(name(p.hand()));
    case PartKind::kJoint: return std::string(info(p.joint()).name);
    case PartKind::kLimb: return std::string(info(p.limb()).name);
  }
  return {};
}

std::string slug(const BodyPart& p) {
  switch (p.kind) {
    case PartKind::kHand: return std::string(slug(p.hand())) + "-hand";
    case PartKind::kJoint: return std::string(info(p.joint()).slug);
    case PartKind::kLimb: return std::string(info(p.limb()).slug);
  }
  return {};
}

Rgb color(const BodyPart& p) {
  switch (p.kind) {
    case PartKind::kHand: return {0, 0, 255};  // docs/seed_app.md: continuous motion blue
    case PartKind::kJoint: return info(p.joint()).color;
    case PartKind::kLimb: return info(p.limb()).color;
  }
  return {};
}

std::optional<Joint> parseJoint(std::string_view text) {
  const std::string s = normalise(text);
  for (const auto& j : kJoints)
    if (s == j.slug) return j.joint;
  return std::nullopt;
}

std::optional<Limb> parseLimb(std::string_view text) {
  const std::string s = applyAliases(normalise(text));
  for (const auto& l : kLimbs)
    if (s == l.slug) return l.limb;
  return std::nullopt;
}

std::optional<BodyPart> parseBodyPart(std::string_view text) {
  if (auto j = parseJoint(text)) return BodyPart::of(*j);
  if (auto l = parseLimb(text)) return BodyPart::of(*l);
  const std::string s = normalise(text);
  if (s == "right-hand") return BodyPart::of(Hand::kRight);
  if (s == "left-hand") return BodyPart::of(Hand::kLeft);
  return std::nullopt;
}

std::vector<BodyPart> parseBodyParts(std::string_view list) {
  std::vector<BodyPart> out;
  auto add = [&](BodyPart p) {
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  };
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const std::size_t comma = list.find(',', pos);
    const std::string_view item =
        list.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos);
    const std::string s = normalise(item);
    if (s == "all-joints") {
      for (const auto& j : kJoints) add(BodyPart::of(j.joint));
    } else if (s == "all-limbs") {
      for (const auto& l : kLimbs) add(BodyPart::of(l.limb));
    } else if (auto p = parseBodyPart(item)) {
      add(*p);
    } else {
      throw std::invalid_argument("unknown body part '" + std::string(item) +
                                  "' (e.g. right-knee, left-upper-leg, spine, head)");
    }
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  return out;
}

}  // namespace dqm::capture
