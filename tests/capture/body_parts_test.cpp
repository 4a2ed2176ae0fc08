#include <gtest/gtest.h>

#include <set>

#include "dqm/capture/body_parts.hpp"
#include "dqm/capture/landmarks.hpp"

using namespace dqm::capture;

TEST(BodyParts, JointNamesColorsAndLandmarks) {
  // docs/seed_app.md "Joint colors".
  EXPECT_EQ(info(Joint::kHead).name, "head");
  EXPECT_EQ(info(Joint::kHead).landmark, pose::kNose);
  EXPECT_EQ(info(Joint::kHead).color, (Rgb{102, 0, 102}));
  EXPECT_EQ(info(Joint::kRightKnee).name, "right knee");
  EXPECT_EQ(info(Joint::kRightKnee).slug, "right-knee");
  EXPECT_EQ(info(Joint::kRightKnee).landmark, pose::kRightKnee);
  EXPECT_EQ(info(Joint::kRightKnee).color, (Rgb{138, 43, 226}));
  EXPECT_EQ(info(Joint::kLeftWrist).color, (Rgb{0, 250, 154}));
  EXPECT_EQ(info(Joint::kLeftAnkle).color, (Rgb{112, 128, 144}));
  EXPECT_EQ(info(Joint::kLeftAnkle).landmark, pose::kLeftAnkle);
  std::set<int> landmarks;
  std::set<std::string_view> slugs;
  for (int i = 0; i < kJointCount; ++i) {
    const auto& j = allJoints()[i];
    EXPECT_EQ(static_cast<int>(j.joint), i);
    landmarks.insert(j.landmark);
    slugs.insert(j.slug);
  }
  EXPECT_EQ(landmarks.size(), 13u);
  EXPECT_EQ(slugs.size(), 13u);
}

TEST(BodyParts, LimbNamesColorsAndLandmarks) {
  EXPECT_EQ(info(Limb::kSpine).color, (Rgb{128, 0, 0}));
  EXPECT_EQ(info(Limb::kSpine).parent, (std::array<int, 2>{11, 12}));
  EXPECT_EQ(info(Limb::kSpine).child, (std::array<int, 2>{23, 24}));
  EXPECT_EQ(info(Limb::kRightUpperArm).name, "right upper arm");
  EXPECT_EQ(info(Limb::kRightUpperArm).parent[0], 12);
  EXPECT_EQ(info(Limb::kRightUpperArm).child[0], 14);
  EXPECT_EQ(info(Limb::kRightLowerArm).child[0], 16);
  EXPECT_EQ(info(Limb::kLeftLowerArm).parent[0], 13);
  EXPECT_EQ(info(Limb::kLeftLowerArm).color, (Rgb{255, 0, 255}));
  EXPECT_EQ(info(Limb::kRightLowerLeg).parent[0], 26);
  EXPECT_EQ(info(Limb::kRightLowerLeg).child[0], 28);
  EXPECT_EQ(info(Limb::kLeftUpperLeg).slug, "left-upper-leg");
  EXPECT_EQ(info(Limb::kLeftUpperLeg).color, (Rgb{255, 69, 0}));
  EXPECT_EQ(info(Limb::kLeftLowerLeg).child[0], 27);
  for (int i = 0; i < kLimbCount; ++i) EXPECT_EQ(static_cast<int>(allLimbs()[i].limb), i);
}

TEST(BodyParts, ParseSlugsNamesAndAliases) {
  EXPECT_EQ(parseBodyPart("right-knee"), BodyPart::of(Joint::kRightKnee));
  EXPECT_EQ(parseBodyPart("Right Knee"), BodyPart::of(Joint::kRightKnee));
  EXPECT_EQ(parseBodyPart("left_upper_leg"), BodyPart::of(Limb::kLeftUpperLeg));
  EXPECT_EQ(parseBodyPart("spine"), BodyPart::of(Limb::kSpine));
  EXPECT_EQ(parseBodyPart("head"), BodyPart::of(Joint::kHead));
  EXPECT_EQ(parseBodyPart("left femur"), BodyPart::of(Limb::kLeftUpperLeg));
  EXPECT_EQ(parseBodyPart("right-forearm"), BodyPart::of(Limb::kRightLowerArm));
  EXPECT_EQ(parseBodyPart("right arm"), BodyPart::of(Limb::kRightUpperArm));
  EXPECT_EQ(parseBodyPart("left tibia"), BodyPart::of(Limb::kLeftLowerLeg));
  EXPECT_EQ(parseBodyPart("right-hand"), BodyPart::of(Hand::kRight));
  EXPECT_FALSE(parseBodyPart("nose"));
  EXPECT_FALSE(parseBodyPart(""));
  EXPECT_FALSE(parseBodyPart("arm"));
  // Every name and slug parses back to its part.
  for (const auto& j : allJoints()) {
    EXPECT_EQ(parseBodyPart(j.name), BodyPart::of(j.joint));
    EXPECT_EQ(parseBodyPart(j.slug), BodyPart::of(j.joint));
    EXPECT_EQ(slug(BodyPart::of(j.joint)), j.slug);
    EXPECT_EQ(color(BodyPart::of(j.joint)), j.color);
  }
  for (const auto& l : allLimbs()) {
    EXPECT_EQ(parseBodyPart(l.name), BodyPart::of(l.limb));
    EXPECT_EQ(name(BodyPart::of(l.limb)), l.name);
  }
}

TEST(BodyParts, ParseLists) {
  const auto v = parseBodyParts("right-knee,left-upper-leg, spine,right-knee");
  ASSERT_EQ(v.size(), 3u);  // duplicates collapse
  EXPECT_EQ(v[0], BodyPart::of(Joint::kRightKnee));
  EXPECT_EQ(v[1], BodyPart::of(Limb::kLeftUpperLeg));
  EXPECT_EQ(v[2], BodyPart::of(Limb::kSpine));
  EXPECT_EQ(parseBodyParts("all-joints").size(), 13u);
  EXPECT_EQ(parseBodyParts("all-limbs").size(), 9u);
  EXPECT_THROW(parseBodyParts("right-knee,elbow"), std::invalid_argument);
  EXPECT_THROW(parseBodyParts(""), std::invalid_argument);
  EXPECT_THROW(parseBodyParts("spine,"), std::invalid_argument);
}
