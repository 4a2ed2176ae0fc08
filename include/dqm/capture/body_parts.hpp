// dqmotion capture: the body parts that can be captured - 2 hands, 13 joints (math §4.1, §5.4.2),
// 9 limbs (math §4.2) - with their display names and colors (docs/seed_app.md), CLI slugs
// and MediaPipe pose landmark indices (design §3).
//
// Names are the seed app's ("right upper arm", "left knee"); slugs are the same in lower case with
// '-' for spaces ("right-upper-arm", "left-knee"). Colors are RGB 0..255.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dqm::capture {

enum class Hand : std::uint8_t { kRight = 0, kLeft = 1 };

/// The 13 joints, in the seed app's order (docs/seed_app.md "Joint colors").
enum class Joint : std::uint8_t {
  kHead, kRightShoulder, kRightElbow, kRightWrist, kLeftShoulder, kLeftElbow, kLeftWrist,
  kRightHip, kRightKnee, kRightAnkle, kLeftHip, kLeftKnee, kLeftAnkle,
};
inline constexpr int kJointCount = 13;

/// The 9 limbs, in the seed app's order (docs/seed_app.md "Limb colors").
enum class Limb : std::uint8_t {
  kSpine, kRightUpperArm, kRightLowerArm, kLeftUpperArm, kLeftLowerArm,
  kRightUpperLeg, kRightLowerLeg, kLeftUpperLeg, kLeftLowerLeg,
};
inline constexpr int kLimbCount = 9;

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

struct JointInfo {
  Joint joint;
  std::string_view name;  ///< "right knee"
  std::string_view slug;  ///< "right-knee"
  int landmark;           ///< MediaPipe pose index; head = nose (0): the seed does not say which
                          ///< landmark its head joint uses, the nose is the head's tracked point.
  Rgb color;
};

struct LimbInfo {
  Limb limb;
  std::string_view name;  ///< "right upper arm"
  std::string_view slug;  ///< "right-upper-arm"
  /// Parent (upper) and child joint as pose landmark pairs: the point is the midpoint of the two
  /// (equal for everything but the spine: mid-shoulder (11,12) -> mid-hip (23,24), design §3).
  std::array<int, 2> parent, child;
  Rgb color;
};

const JointInfo& info(Joint j);
const LimbInfo& info(Limb l);
const std::array<JointInfo, kJointCount>& allJoints();
const std::array<LimbInfo, kLimbCount>& allLimbs();
std::string_view name(Hand h);  ///< "right hand" / "left hand"
std::string_view slug(Hand h);  ///< "right" / "left"

/// What a capture track follows.
enum class PartKind : std::uint8_t { kHand, kJoint, kLimb };
std::string_view toString(PartKind k);  ///< "hand" / "joint" / "limb" (the files' and users' word)
/// "hand", "joint" or "limb" (the plurals too); nullopt otherwise.
std::optional<PartKind> partKindFromString(std::string_view s);
struct BodyPart {
  PartKind kind = PartKind::kHand;
  int id = 0;  ///< the Hand, Joint or Limb enum value
  static BodyPart of(Hand h) { return {PartKind::kHand, static_cast<int>(h)}; }
  static BodyPart of(Joint j) { return {PartKind::kJoint, static_cast<int>(j)}; }
  static BodyPart of(Limb l) { return {PartKind::kLimb, static_cast<int>(l)}; }
  Hand hand() const { return static_cast<Hand>(id); }
  Joint joint() const { return static_cast<Joint>(id); }
  Limb limb() const { return static_cast<Limb>(id); }
  friend bool operator==(const BodyPart&, const BodyPart&) = default;
};
std::string name(const BodyPart& p);  ///< "right hand", "left knee", "spine"
std::string slug(const BodyPart& p);  ///< "right-hand", "left-knee", "spine"
/// Color of a joint or limb (docs/seed_app.md); hands draw in the continuous-motion blue
/// (0,0,255).
Rgb color(const BodyPart& p);

/// Parse one joint or limb name or slug, case-insensitive, ' ' and '_' read as '-'
/// ("right-knee", "Right Knee", "left_upper_leg"). The seed's own words are accepted as aliases:
/// arm = upper arm, forearm = lower arm, femur/thigh = upper leg, tibia/shin = lower leg.
/// nullopt when unknown.
std::optional<BodyPart> parseBodyPart(std::string_view text);
std::optional<Joint> parseJoint(std::string_view text);
std::optional<Limb> parseLimb(std::string_view text);
/// A comma-separated list ("right-knee,left-upper-leg"); throws std::invalid_argument naming the
/// first unknown entry. "all-joints" / "all-limbs" expand to every joint / limb.
std::vector<BodyPart> parseBodyParts(std::string_view list);

}  // namespace dqm::capture
