// `dqmotion render` end to end: runs the built command, checks its pictures by properties
// (size, background, colors where the motion's projection says they must be) and its exit codes.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <opencv2/videoio.hpp>

#include "common/paper_tables.hpp"
#include "dqm/io/convert.hpp"
#include "dqm/render/camera.hpp"
#include "dqm/render/figure.hpp"
#include "dqm/render/image.hpp"
#include "dqm/render/scene.hpp"
#include "render/gl_support.hpp"
#include "render/svg_check.hpp"
#if DQM_TEST_HAVE_MOTION
#include "dqm/motion/motion.hpp"
#endif

namespace fs = std::filesystem;
using namespace dqm;
using namespace dqm::render;

namespace {
const std::string kTable = dqm::testing::paperTable("table_3_1_planar.csv");

int run(const std::string& args) {
  const std::string cmd = std::string(DQM_CLI) + " render " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

fs::path tmp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("dqm_render_cli_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir / name;
}

/// Removes this process' temporary folder when the tests end.
struct TmpCleanup : ::testing::Environment {
  void TearDown() override { fs::remove_all(tmp("x").parent_path()); }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new TmpCleanup);

bool glAvailable(std::string* why) { return dqm::render::testing::renderer(why) != nullptr; }

#define REQUIRE_GL()                                                   \
  do {                                                                 \
    std::string why;                                                   \
    if (!glAvailable(&why)) GTEST_SKIP() << "no OpenGL context: " << why; \
  } while (0)

/// The table as the command reads it: io's conversion into W (design §8, convert.hpp).
std::vector<DualQuaternion> tableKeys() { return io::readTracks(kTable).tracks.at(0).presentPoses(); }
std::vector<RigidTransform> tablePoses() { return toRigid(tableKeys()); }
}  // namespace

TEST(RenderCli, TrajectoryOfTable31WhereItProjects) {
  REQUIRE_GL();
  const auto out = tmp("traj.png");
  ASSERT_EQ(run(kTable + " --trajectory --density 1 --bare --background black --size 400x300 -o " + out.string()), 0);
  const Image img = readImage(out);
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 300);
  EXPECT_EQ(img.at(0, 0), colors::kBlack);
  EXPECT_EQ(img.at(399, 299), colors::kBlack);
  // The command frames everything drawn (the translations and the frames' extents) in the front
  // view: so does this test.
  const auto poses = tablePoses();
  Scene s;
  s.layers.push_back({"", poses});
  OrbitCamera cam;
  frameTightly(cam, drawnBounds(s), View::kFront, 400, 300);
  int hits = 0;
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    const auto p = cam.project(0.5 * (poses[i].d + poses[i + 1].d), 400, 300);
    ASSERT_TRUE(p);
    hits += dqm::render::testing::colorNear(img, p->x(), p->y(), colors::kContinuous, 2, 0.6) ? 1 : 0;
  }
  EXPECT_GE(hits, static_cast<int>(poses.size()) - 2);
  // Far from the path (the picture's left edge strip) there is nothing.
  for (int y = 0; y < 300; y += 10) EXPECT_EQ(img.at(3, y), colors::kBlack);
}

TEST(RenderCli, WhiteBackgroundAndViews) {
  REQUIRE_GL();
  for (const char* view : {"front", "side", "top", "iso"}) {
    const auto out = tmp(std::string(view) + ".png");
    ASSERT_EQ(run(kTable + " --white --frames --view " + view + " --size 320x240 -o " + out.string()), 0)
        << view;
    const Image img = readImage(out);
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(img.at(0, 0), colors::kWhite);
    // Frames drawn: many non-background pixels, some of them green (y axes), except in the top
    // view: the planar poses' x and y axes lie in W's xy plane, seen edge-on from above, and
    // their purple z axes show.
    int drawn = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) drawn += img.at(x, y) != colors::kWhite ? 1 : 0;
    EXPECT_GT(drawn, 50) << view;
    EXPECT_GT(dqm::render::testing::countShade(img, std::string(view) == "top" ? colors::kAxisZ : colors::kAxisY), 5)
        << view;
  }
}

#if DQM_TEST_HAVE_MOTION
TEST(RenderCli, OverlaidMotionsInSeedColors) {
  REQUIRE_GL();
  const auto out = tmp("motions.png");
  ASSERT_EQ(run(kTable + " --motion bezier --motion bspline:3 --density 5 --bare --background black --size 480x360 -o " +
                out.string()),
            0);
  const Image img = readImage(out);
  Scene s;
  s.layers.push_back({"keys", tablePoses()});
  std::vector<std::vector<RigidTransform>> motions;
  for (auto method : {motion::Method::kBezier, motion::Method::kBSpline}) {
    motion::MotionSpec spec;
    spec.method = method;
    spec.degree = 3;
    spec.clamp_degree = true;
    const auto poses = tableKeys();
    motions.push_back(toRigid(motion::designMotion(poses, spec).sample(100)));
    s.layers.push_back({"m", motions.back()});
  }
  OrbitCamera cam;
  frameTightly(cam, drawnBounds(s), View::kFront, 480, 360);
  const Rgb want[2] = {colors::kBezier, colors::kBSplineApprox};
  for (int m = 0; m < 2; ++m) {
    int hits = 0, total = 0;
    for (std::size_t i = 0; i + 1 < motions[m].size(); i += 5, ++total) {
      const auto p = cam.project(0.5 * (motions[m][i].d + motions[m][i + 1].d), 480, 360);
      hits += dqm::render::testing::colorNear(img, p->x(), p->y(), want[m], 2, 0.6) ? 1 : 0;
    }
    EXPECT_GE(hits, total * 8 / 10) << "motion " << m;
  }
}
#endif

TEST(RenderCli, VideoAndPlot) {
  REQUIRE_GL();
  const auto mp4 = tmp("v.mp4");
  ASSERT_EQ(run(kTable + " --object --size 320x240 --fps 10 -o " + mp4.string()), 0);
  cv::VideoCapture cap(mp4.string());
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)), 8);  // one frame per row
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), 320);
  const auto png = tmp("plot.png");
  ASSERT_EQ(run(kTable + " --plot --size 640x600 -o " + png.string()), 0);
  const Image plot = readImage(png);
  EXPECT_EQ(plot.width, 640);
  EXPECT_EQ(plot.height, 600);
  EXPECT_EQ(plot.at(1, 1), colors::kWhite);
  EXPECT_GT(dqm::render::testing::countShade(plot, colors::kContinuous, 0.8), 100);  // the data, dashed blue
}

TEST(RenderCli, BadInputsGiveDocumentedExitCodes) {
  const auto out = tmp("bad.png");
  EXPECT_EQ(run("/no/such/file.csv -o " + out.string()), 2);
  EXPECT_EQ(run(kTable + " --size 12 -o " + out.string()), 2);
  EXPECT_EQ(run(kTable + " --view diagonal -o " + out.string()), 2);
  EXPECT_EQ(run(kTable + " -o " + tmp("x.gif").string()), 2);
  EXPECT_EQ(run(kTable + " --svg -o " + tmp("x.mp4").string()), 2);  // --svg goes beside a .png
  EXPECT_EQ(run(kTable + " --plot -o " + tmp("p.mp4").string()), 2);
  EXPECT_EQ(run(kTable + " --background grey -o " + out.string()), 1);  // not white | black: usage
  EXPECT_EQ(run(kTable + " --density 0 -o " + out.string()), 1);  // out of range: usage
  EXPECT_EQ(run(kTable), 1);                                       // -o missing
  const auto junk = tmp("junk.csv");
  {
    std::FILE* f = std::fopen(junk.c_str(), "w");
    std::fputs("this is not a pose file\n1,2,3\n", f);
    std::fclose(f);
  }
  EXPECT_EQ(run(junk.string() + " -o " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
}

// ---- figures for papers (issue 15) -------------------------------------------------------------

namespace {
using dqm::render::testing::elementsNamed;
using dqm::render::testing::hexColor;
using dqm::render::testing::parseXml;
using dqm::render::testing::XmlElement;

std::vector<XmlElement> readSvg(const fs::path& p) {
  std::ifstream in(p);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  std::vector<XmlElement> all;
  std::string why;
  EXPECT_TRUE(parseXml(text, all, &why)) << p << ": " << why;
  return all;
}
std::set<std::string> svgTexts(const std::vector<XmlElement>& all) {
  std::set<std::string> out;
  for (const auto& e : elementsNamed(all, "text")) out.insert(e.text);
  return out;
}
/// How many <text> elements say exactly `what`.
int textCount(const std::vector<XmlElement>& all, const std::string& what) {
  int n = 0;
  for (const auto& e : elementsNamed(all, "text")) n += e.text == what ? 1 : 0;
  return n;
}
int strokes(const std::vector<XmlElement>& all, Rgb c) {
  int n = 0;
  for (const auto& e : elementsNamed(all, "polyline")) n += e.attrs.count("stroke") && e.attrs.at("stroke") == hexColor(c) ? 1 : 0;
  return n;
}
bool borderIs(const Image& img, Rgb bg, int band) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if ((x < band || y < band || x >= img.width - band || y >= img.height - band) && img.at(x, y) != bg) return false;
  return true;
}
}  // namespace

TEST(RenderCliFigure, SvgWithoutGlListsEveryMotionInItsColor) {
  // -o x.svg projects on the CPU: no GL context needed.
  const auto svg = tmp("fig.svg");
  ASSERT_EQ(run(kTable + " --keys --trajectory --motion screw --motion bezier --motion bspline:3 "
                         "--motion interpolate:3:chord --size 800x500 -o " + svg.string()),
            0);
  const auto all = readSvg(svg);
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all.front().attrs.at("width"), "800");
  EXPECT_TRUE(elementsNamed(all, "image").empty());
  // White background (the default): the first shape is a white rectangle over the whole picture.
  ASSERT_FALSE(elementsNamed(all, "rect").empty());
  EXPECT_EQ(elementsNamed(all, "rect")[0].attrs.at("fill"), "#ffffff");
  const auto t = svgTexts(all);
  // One input: its name is the title, the legend says what each layer is.
  for (const char* want : {"table_3_1_planar", "key positions", "screw", "bezier", "bspline p=3", "interpolate p=3"})
    EXPECT_EQ(t.count(want), 1u) << want;
  // Each motion drawn in its seed color (its trajectory's segments), and its swatch too.
  for (Rgb c : {colors::kScrew, colors::kBezier, colors::kBSplineApprox, colors::kBSplineInterp})
    EXPECT_GT(strokes(all, c), 50) << hexColor(c);
  // Black on request.
  const auto black = tmp("black.svg");
  ASSERT_EQ(run(kTable + " --background black -o " + black.string()), 0);
  EXPECT_EQ(elementsNamed(readSvg(black), "rect")[0].attrs.at("fill"), "#000000");
}

TEST(RenderCliFigure, PngWithSvgBesideWhiteByDefault) {
  REQUIRE_GL();
  const auto png = tmp("both.png");
  ASSERT_EQ(run(kTable + " --frames --motion bezier --svg --size 640x400 -o " + png.string()), 0);
  const Image img = readImage(png);
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 400);
  EXPECT_EQ(img.at(0, 0), colors::kWhite);
  EXPECT_EQ(img.at(639, 399), colors::kWhite);
  EXPECT_GT(dqm::render::testing::countShade(img, colors::kBezier, 0.8), 100);
  const auto all = readSvg(tmp("both.svg"));
  EXPECT_EQ(svgTexts(all).count("bezier"), 1u);
  EXPECT_GT(strokes(all, colors::kBezier), 50);
  const auto black = tmp("black.png");
  ASSERT_EQ(run(kTable + " --background black -o " + black.string()), 0);
  EXPECT_EQ(readImage(black).at(0, 0), colors::kBlack);
}

TEST(RenderCliFigure, LimbTableFramedWithNothingAtTheBorder) {
  // Demo table_4_2_spine was clipped: its cylinders reach beyond the translations' box.
  REQUIRE_GL();
  const std::string spine = dqm::testing::paperTable("table_4_2_spine.csv");
  for (const char* view : {"front", "iso"}) {
    const auto png = tmp(std::string("spine_") + view + ".png");
    ASSERT_EQ(run(spine + " --keys --trajectory --bare --view " + view + " --motion bspline:3 --size 400x300 -o " +
                  png.string()),
              0);
    const Image img = readImage(png);
    EXPECT_TRUE(borderIs(img, colors::kWhite, 3)) << view;
    int drawn = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) drawn += img.at(x, y) != colors::kWhite ? 1 : 0;
    EXPECT_GT(drawn, 2000) << view;
  }
}

TEST(RenderCliFigure, PlotSvgAxesUnitsAndLegend) {
  const auto svg = tmp("plot.svg");
  ASSERT_EQ(run(kTable + " --plot --motion bezier --motion bspline:3 --size 900x600 -o " + svg.string()), 0);
  const auto all = readSvg(svg);
  const auto t = svgTexts(all);
  for (const char* want : {"position x", "position y", "position z", "x (px, frame W)", "key positions", "bezier",
                           "bspline p=3"})
    EXPECT_EQ(t.count(want), 1u) << want;
  // A paper table has no times: the motions' parameter u is the x axis.
  EXPECT_EQ(textCount(all, "motion parameter u (no times)"), 3);  // one x axis per panel
  EXPECT_GT(strokes(all, colors::kBezier), 3);  // three panels and the swatch
  // A timed capture: seconds.
  const auto timed = tmp("timed.svg");
  ASSERT_EQ(run(std::string(DQM_DATA_DIR) + "/captures/vtest_head_px.csv" + " --plot -o " + timed.string()), 0);
  EXPECT_EQ(textCount(readSvg(timed), "t (s)"), 3);
}
