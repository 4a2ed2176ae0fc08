// Tests for the seed app's .txt import/export: round trips (hand planar and spatial, joints, limbs
// planar and spatial), agreement with what the seed app wrote for the paper's own tables, the
// conversions into W, and every malformed case naming file, line and field.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "common/paper_tables.hpp"
#include "common/random_poses.hpp"
#include "dqm/io/error.hpp"
#include "dqm/io/number_format.hpp"
#include "dqm/io/paper_tables.hpp"
#include "dqm/io/seed_txt.hpp"

using namespace dqm;
using namespace dqm::io;
using dqm::test::randomUnitQuaternion;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Same rigid pose: rotation matrices and translations agree (tolerance in px for d).
void expectSamePose(const DualQuaternion& a, const DualQuaternion& b, double rtol, double dtol,
                    const std::string& what) {
  const RigidTransform A = rigidFromDualQuat(a), B = rigidFromDualQuat(b);
  EXPECT_LE((A.R - B.R).cwiseAbs().maxCoeff(), rtol) << what;
  EXPECT_LE((A.d - B.d).norm(), dtol) << what;
}

void expectSameFile(const SeedFile& a, const SeedFile& b, double rtol, double dtol) {
  ASSERT_EQ(a.parts.size(), b.parts.size());
  for (std::size_t k = 0; k < a.parts.size(); ++k) {
    EXPECT_EQ(a.parts[k].name, b.parts[k].name);
    ASSERT_EQ(a.parts[k].poses.size(), b.parts[k].poses.size());
    for (std::size_t i = 0; i < a.parts[k].poses.size(); ++i)
      expectSamePose(a.parts[k].poses[i], b.parts[k].poses[i], rtol, dtol,
                     a.parts[k].name + " pose " + std::to_string(i));
  }
}

Vec3 randomPoint(std::mt19937_64& rng, bool planar) {
  std::uniform_real_distribution<double> x(-320, 320), y(-240, 240), z(-300, 300);
  return {x(rng), y(rng), planar ? 0.0 : z(rng)};
}

Vec3 randomDirection(std::mt19937_64& rng, bool planar) {
  std::normal_distribution<double> n;
  Vec3 v(n(rng), n(rng), planar ? 0.0 : n(rng));
  return v.normalized();
}

/// Shortest rotation (0,-1,0) -> v: design §3's limb rotation, computed independently here.
Quaternion limbQuat(const Vec3& v) {
  const Vec3 a(0, -1, 0);
  const Vec3 c = a.cross(v);
  return quatFromAxisAngle(c.normalized(), std::atan2(c.norm(), a.dot(v)));
}

ParseError errorOf(const std::string& text, SeedOptions o = {}) {
  try {
    parseSeedTxt(text, "bad.txt", o);
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no ParseError for:\n" << text;
  return ParseError("", 0, "", "");
}

bool mentions(const SeedFile& f, const std::string& word) {
  for (const auto& a : f.assumptions)
    if (a.find(word) != std::string::npos) return true;
  return false;
}

std::string seedLine(const std::array<double, 4>& r, const Vec3& d) {
  auto f = [](double v) { return formatDouble(v); };
  return f(r[0]) + "," + f(r[1]) + "," + f(r[2]) + "," + f(r[3]) + " " + f(d.x()) + "," + f(d.y()) +
         "," + f(d.z());
}

std::string table(const std::string& name) { return dqm::testing::paperTable(name); }

}  // namespace

TEST(SeedTxt, HandPlanarRoundTrip) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  for (SeedOptions o : {SeedOptions{}, SeedOptions{1280, 720, SeedMode::kAuto}}) {
    SeedFile f;
    f.kind = SeedKind::kContinuousMotion;
    f.mode = SeedMode::kPlanar;
    f.parts.push_back({"right hand", {}});
    for (int i = 0; i < 50; ++i)
      f.parts[0].poses.push_back(
          dualQuatFromRotationTranslation(quatFromAxisAngle({0, 0, 1}, ang(rng)), randomPoint(rng, true)));
    const std::string text = formatSeedTxt(f, o);
    EXPECT_EQ(text.substr(0, text.find('\n')), "continuous motion");
    const SeedFile back = parseSeedTxt(text, "rt.txt", o);
    EXPECT_EQ(back.kind, SeedKind::kContinuousMotion);
    EXPECT_FALSE(back.key_positions);
    EXPECT_EQ(back.mode, SeedMode::kPlanar);
    EXPECT_TRUE(mentions(back, "recognised as planar"));
    // angles pass through atan2 twice and positions through one scale and back: ~1e-13
    expectSameFile(f, back, 1e-12, 1e-9);
  }
}

TEST(SeedTxt, HandSpatialRoundTrip) {
  std::mt19937_64 rng(12);
  SeedFile f;
  f.kind = SeedKind::kKeyPositionCapture;
  f.key_positions = true;
  f.mode = SeedMode::kSpatial;
  f.parts.push_back({"right hand", {}});
  for (int i = 0; i < 40; ++i)
    f.parts[0].poses.push_back(
        dualQuatFromRotationTranslation(randomUnitQuaternion(rng), randomPoint(rng, false)));
  const std::string text = formatSeedTxt(f);
  EXPECT_EQ(text.substr(0, text.find('\n')), "key position capture-key positions");
  const SeedFile back = parseSeedTxt(text, "rt.txt");
  EXPECT_EQ(back.mode, SeedMode::kSpatial);
  EXPECT_TRUE(back.key_positions);
  EXPECT_TRUE(mentions(back, "scalar-first"));
  expectSameFile(f, back, 1e-12, 1e-9);
}

TEST(SeedTxt, SpatialRestPoseIsTheAppsHalfTurn) {
  // The app's own frame at rest (palm to camera, fingers up) is a half turn about the image z:
  // its scalar-first quaternion is (0, 0, 0, 1). Table 3.2's first rows are close to it.
  const std::string text = "continuous motion\n0,0,0,1 -0.5,-0.5,-0.1\n";
  const SeedFile f = parseSeedTxt(text, "rest.txt");
  EXPECT_EQ(f.mode, SeedMode::kSpatial);
  const RigidTransform T = rigidFromDualQuat(f.parts[0].poses[0]);
  EXPECT_LE((T.R - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((T.d - Vec3(0, 0, -64)).norm(), 1e-12);  // centre of 640x480, z = -0.1*640
}

TEST(SeedTxt, JointsRoundTripPlanarAndSpatial) {
  std::mt19937_64 rng(13);
  for (bool planar : {true, false}) {
    SeedFile f;
    f.kind = SeedKind::kJointMotion;
    f.mode = planar ? SeedMode::kPlanar : SeedMode::kSpatial;
    for (const char* n : {"right wrist", "left knee", "head"}) {
      SeedPart p{n, {}};
      for (int i = 0; i < 20; ++i)
        p.poses.push_back(dualQuatFromRotationTranslation(Quaternion::identity(), randomPoint(rng, planar)));
      f.parts.push_back(p);
    }
    const std::string text = formatSeedTxt(f);
    std::istringstream ss(text);
    std::string l1, l2, l3;
    std::getline(ss, l1);
    std::getline(ss, l2);
    std::getline(ss, l3);
    EXPECT_EQ(l1, "joint motion");
    EXPECT_EQ(l2, "right wrist");
    EXPECT_EQ(l3.substr(0, 8), "0,0,0,1 ");
    const SeedFile back = parseSeedTxt(text, "rt.txt");
    EXPECT_EQ(back.mode, f.mode);
    expectSameFile(f, back, 0.0, 1e-9);
  }
}

TEST(SeedTxt, JointPositionsAreNotNegated) {
  // the app wrote [x, y, -z] in normalised units directly (no eqn 2.6 on joints)
  const SeedFile f = parseSeedTxt("joint motion\nright knee\n0,0,0,1 0.75,0.25,0.1\n", "j.txt");
  const Vec3 d = translation(f.parts[0].poses[0]);
  EXPECT_LE((d - Vec3(160, 120, 64)).norm(), 1e-12);
}

TEST(SeedTxt, LimbsRoundTripPlanarAndSpatial) {
  std::mt19937_64 rng(14);
  for (bool planar : {true, false}) {
    SeedFile f;
    f.kind = SeedKind::kLimbMotion;
    f.key_positions = true;
    f.mode = planar ? SeedMode::kPlanar : SeedMode::kSpatial;
    for (const char* n : {"spine", "right upper arm", "left lower leg"}) {
      SeedPart p{n, {}};
      for (int i = 0; i < 25; ++i)
        p.poses.push_back(dualQuatFromRotationTranslation(limbQuat(randomDirection(rng, planar)),
                                                          randomPoint(rng, planar)));
      f.parts.push_back(p);
    }
    const std::string text = formatSeedTxt(f);
    EXPECT_EQ(text.substr(0, text.find('\n')), "limb motion-key positions");
    const SeedFile back = parseSeedTxt(text, "rt.txt");
    EXPECT_EQ(back.mode, f.mode);
    EXPECT_TRUE(back.key_positions);
    expectSameFile(f, back, 1e-12, 1e-9);
  }
}

TEST(SeedTxt, LimbDirectionIsRescaledToPixels) {
  // A limb at 45 degrees in normalised units (0.1 right, 0.1 down) is 64 px right, 48 px down
  // in a 640x480 image: the W limb direction must be unit(64, -48, 0).
  const Vec3 v(0.1, 0.1, 0);
  const Vec3 a(0, 1, 0);
  const Quaternion q = quatFromAxisAngle(a.cross(v).normalized(), std::acos(a.dot(v.normalized())));
  const std::string text = "limb motion\nright lower arm\n" +
                           seedLine({q.x, q.y, q.z, q.w}, Vec3(-0.5, -0.5, 0)) + "\n";
  const SeedFile f = parseSeedTxt(text, "l.txt");
  const Vec3 dir = rotate(f.parts[0].poses[0].real, Vec3(0, -1, 0));
  EXPECT_LE((dir - Vec3(64, -48, 0).normalized()).norm(), 1e-12);
}

TEST(SeedTxt, PaperTable31AsTheAppWroteIt) {
  // What the app's saveKey wrote for Table 3.1's planar key positions: Q, then eqn 2.6 as
  // printed (= -d) in normalised units. Importing it gives the positions in W, and exporting
  // again reproduces the app's numbers.
  const PaperTable t = readPaperTable(table("table_3_1_planar.csv"));
  std::string text = "key position capture-key positions\n";
  for (const auto& dq : t.poses())
    text += seedLine(dq.real.array(), translationSeedEqn26AsPrinted(dq)) + "\n";
  const SeedFile f = parseSeedTxt(text, "table31.txt");
  EXPECT_EQ(f.mode, SeedMode::kPlanar);
  ASSERT_EQ(f.parts[0].poses.size(), t.rows.size());
  const auto poses = t.poses();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Vec3 dn = translation(poses[i]);  // normalised image units
    const Vec3 want((dn.x() - 0.5) * 640, (0.5 - dn.y()) * 480, 0);
    EXPECT_LE((translation(f.parts[0].poses[i]) - want).norm(), 1e-9) << i;
  }
  const std::string again = formatSeedTxt(f);
  const SeedFile g = parseSeedTxt(again, "again.txt");
  expectSameFile(f, g, 1e-12, 1e-9);
  // line by line, the numbers are the app's: d exactly, Q up to its (printed, 6-digit) norm
  std::istringstream a(text), b(again);
  std::string la, lb;
  std::getline(a, la);
  std::getline(b, lb);
  EXPECT_EQ(la, lb);
  auto numbers = [](std::string l) {
    std::replace(l.begin(), l.end(), ' ', ',');
    std::istringstream x(l);
    std::vector<double> v;
    std::string s;
    while (std::getline(x, s, ',')) v.push_back(std::stod(s));
    return v;
  };
  while (std::getline(a, la) && std::getline(b, lb)) {
    const auto va = numbers(la), vb = numbers(lb);
    ASSERT_EQ(va.size(), 7u);
    ASSERT_EQ(vb.size(), 7u);
    const double na = std::sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2] + va[3] * va[3]);
    const double sign = va[3] * vb[3] >= 0 ? 1 : -1;
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(sign * vb[k], va[k] / na, 1e-12) << la << " vs " << lb;
    for (int k = 4; k < 7; ++k) EXPECT_NEAR(vb[k], va[k], 1e-12) << la << " vs " << lb;
  }
}

TEST(SeedTxt, PaperLimbTablesAsTheAppWroteThem) {
  for (const char* name : {"table_4_1_femur.csv", "table_4_2_spine.csv"}) {
    const PaperTable t = readPaperTable(table(name));
    std::string text = "limb motion-key positions\nright upper leg\n";
    for (const auto& dq : t.poses())
      text += seedLine(dq.real.array(), translationSeedEqn26AsPrinted(dq)) + "\n";
    const SeedFile f = parseSeedTxt(text, name);
    EXPECT_EQ(f.mode, SeedMode::kPlanar) << name;
    EXPECT_TRUE(mentions(f, "limb rotations recomputed"));
    const SeedFile g = parseSeedTxt(formatSeedTxt(f), name);
    expectSameFile(f, g, 1e-12, 1e-9);
    // each limb direction in W is the normalised-unit direction rescaled to 640x480 and y-flipped
    const auto poses = t.poses();
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Vec3 vImg = rotate(poses[i].real, Vec3(0, 1, 0));
      const Vec3 want = Vec3(vImg.x() * 640, -vImg.y() * 480, 0).normalized();
      EXPECT_LE((rotate(f.parts[0].poses[i].real, Vec3(0, -1, 0)) - want).norm(), 1e-12) << name << i;
    }
  }
}

TEST(SeedTxt, PaperTable32SpatialAsTheAppWroteIt) {
  // Table 3.2 is the app's own spatial dual quaternion: real part scalar-first and not unit.
  const PaperTable t = readPaperTable(table("table_3_2_spatial.csv"));
  std::string text = "continuous motion\n";
  for (const auto& row : t.rows) {
    const DualQuaternion literal = DualQuaternion::fromArray(row.printed);  // as the app held it
    text += seedLine({row.printed[0], row.printed[1], row.printed[2], row.printed[3]},
                     translationSeedEqn26AsPrinted(literal)) + "\n";
  }
  const SeedFile f = parseSeedTxt(text, "table32.txt");
  EXPECT_EQ(f.mode, SeedMode::kSpatial);
  EXPECT_TRUE(mentions(f, "not unit"));
  EXPECT_TRUE(mentions(f, "not recoverable"));
  // near the rest pose the app's quaternion is close to its half turn, so W rotations are small
  const RigidTransform T0 = rigidFromDualQuat(f.parts[0].poses[0]);
  EXPECT_GT(T0.R.trace(), 2.5);  // within ~40 degrees of the identity
  const SeedFile g = parseSeedTxt(formatSeedTxt(f), "again.txt");
  expectSameFile(f, g, 1e-12, 1e-9);
}

TEST(SeedTxt, ImageSizeAndModeAreStatedAndForceable) {
  const std::string text = "continuous motion\n0,0,0,1 -0.5,-0.5,0\n";
  const SeedFile a = parseSeedTxt(text, "a.txt");
  EXPECT_TRUE(mentions(a, "640x480"));
  SeedOptions o;
  o.mode = SeedMode::kSpatial;
  o.width = 100;
  o.height = 50;
  const SeedFile b = parseSeedTxt(text, "a.txt", o);
  EXPECT_EQ(b.mode, SeedMode::kSpatial);
  EXPECT_TRUE(mentions(b, "100x50"));
  EXPECT_TRUE(mentions(b, "as requested"));
  o.width = 0;
  EXPECT_THROW(parseSeedTxt(text, "a.txt", o), std::invalid_argument);
}

TEST(SeedTxt, HeaderVariants) {
  const std::string pose = "\n0,0,0,1 -0.5,-0.5,0\n";
  struct H {
    std::string header;
    SeedKind kind;
    bool key;
  };
  for (const H& h : {H{"continuous motion", SeedKind::kContinuousMotion, false},
                     H{"continuous motion-key positions", SeedKind::kContinuousMotion, true},
                     H{"key position capture", SeedKind::kKeyPositionCapture, true},
                     H{"key position capture-key positions", SeedKind::kKeyPositionCapture, true}}) {
    const SeedFile f = parseSeedTxt(h.header + pose, "h.txt");
    EXPECT_EQ(f.kind, h.kind) << h.header;
    EXPECT_EQ(f.key_positions, h.key) << h.header;
    EXPECT_TRUE(looksLikeSeedTxt(h.header + pose));
  }
  EXPECT_TRUE(looksLikeSeedTxt("joint motion-key positions\nhead\n"));
  EXPECT_FALSE(looksLikeSeedTxt("label,q0,q1\n"));
  // CRLF line endings read the same
  const SeedFile c = parseSeedTxt("joint motion\r\nhead\r\n0,0,0,1 0.5,0.5,0\r\n", "crlf.txt");
  EXPECT_EQ(c.parts[0].name, "head");
}

TEST(SeedTxt, ExportRejectsWhatTheFormatCannotHold) {
  SeedFile f;
  f.kind = SeedKind::kContinuousMotion;
  f.mode = SeedMode::kPlanar;
  f.parts.push_back({"right hand", {dualQuatFromRotationTranslation(quatFromAxisAngle({1, 0, 0}, 0.3), {0, 0, 0})}});
  EXPECT_THROW(formatSeedTxt(f), std::invalid_argument);  // rotates out of the image plane
  f.mode = SeedMode::kAuto;
  EXPECT_THROW(formatSeedTxt(f), std::invalid_argument);
  f.mode = SeedMode::kSpatial;
  EXPECT_NO_THROW(formatSeedTxt(f));
  f.parts.push_back(f.parts[0]);
  EXPECT_THROW(formatSeedTxt(f), std::invalid_argument);  // two hands
  SeedFile j;
  j.kind = SeedKind::kJointMotion;
  j.mode = SeedMode::kSpatial;
  j.parts = {{"right knee", {DualQuaternion::identity()}}, {"left knee", {}}};
  EXPECT_THROW(formatSeedTxt(j), std::invalid_argument);  // empty part
  j.parts[1] = {"left kne", {DualQuaternion::identity()}};
  EXPECT_THROW(formatSeedTxt(j), std::invalid_argument);  // unknown name
}

TEST(SeedTxt, MalformedFilesNameFileLineAndField) {
  struct Case {
    std::string text;
    std::size_t line;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"", 1, "header"},
      {"continuous motions\n0,0,0,1 0,0,0\n", 1, "header"},
      {"continuous motion\n", 2, "r0"},
      {"continuous motion\n0,0,0,1 0,0,0\n0,0,0.4\n", 3, "dx"},
      {"continuous motion\n0,0,1 0,0,0\n", 2, "r3"},
      {"continuous motion\n0,0,0,1,1 0,0,0\n", 2, "r3"},
      {"continuous motion\n0,0,0,1 0,0\n", 2, "dz"},
      {"continuous motion\n0,0,0,1 0,0,0 7\n", 2, "dz"},
      {"continuous motion\n0,0,x,1 0,0,0\n", 2, "r2"},
      {"continuous motion\n0,0,0,1 0,NaN,0\n", 2, "dy"},
      {"continuous motion\n0,0,0,1 0,0,inf\n", 2, "dz"},
      {"continuous motion\n0,0,0,0 0,0,0\n", 2, "r0"},
      {"continuous motion\n0,0,0,1 ,0,0\n", 2, "dx"},
      {"joint motion\n0,0,0,1 0,0,0\n", 2, "name"},
      {"joint motion\nright elbo\n0,0,0,1 0,0,0\n", 2, "name"},
      {"joint motion\nright upper arm\n0,0,0,1 0,0,0\n", 2, "name"},  // a limb in a joint file
      {"joint motion\nhead\nleft knee\n0,0,0,1 0,0,0\n", 2, "name"},
      {"joint motion\nhead\n0,0,0,1 0,0,0\nhead\n0,0,0,1 0,0,0\n", 4, "name"},
      {"joint motion\nhead\n0,0,0,1 0,0,0\nleft knee\n", 4, "name"},
      {"limb motion\nspine\n0,0,0,1 0,0,0\n0,0,0,1 0,0,0\nright upper arm\n0,0,0,1 0,0,0\n", 5,
       "frames"},
      {"limb motion\n", 2, "name"},
  };
  for (const auto& c : cases) {
    const ParseError e = errorOf(c.text);
    EXPECT_EQ(e.file(), "bad.txt");
    EXPECT_EQ(e.line(), c.line) << c.text << " -> " << e.what();
    EXPECT_EQ(e.field(), c.field) << c.text << " -> " << e.what();
  }
  SeedOptions planar;
  planar.mode = SeedMode::kPlanar;
  const ParseError e = errorOf("continuous motion\n0,0.2,0,1 0,0,0\n", planar);
  EXPECT_EQ(e.field(), "r1");
  EXPECT_THROW(readSeedTxt("/nonexistent/x.txt"), ParseError);
}
