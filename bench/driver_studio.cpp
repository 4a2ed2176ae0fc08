// The studio's 3D view with 10 000 captured poses: time per UI frame of the motion pane (scene
// from the controller + instanced GL draw, finished), headless (EGL). Prints numbers; not a test.
//   driver_studio [poses=10000] [frames=30] [WxH=1066x536] [msaa samples=4]
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "controller.hpp"
#include "dqm/render/renderer.hpp"
#include "render/studio/synthetic_landmarks.hpp"

using namespace dqm;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const int poses = argc > 1 ? std::atoi(argv[1]) : 10000;
  const int frames = argc > 2 ? std::atoi(argv[2]) : 30;
  int w = 1066, h = 536;  // the 3D pane of a 1600x1000 window
  if (argc > 3) std::sscanf(argv[3], "%dx%d", &w, &h);
  // A landmark sequence with enough pauses for `poses` frames (one pose per frame).
  std::vector<studio::testdata::HandKey> keys;
  for (int k = 0; static_cast<int>(keys.size()) * 168 < poses + 168; ++k)
    keys.push_back({Vec3(200 * std::cos(0.3 * k), 150 * std::sin(0.5 * k), 40 * std::sin(0.2 * k)), 0.4 * std::sin(0.7 * k)});
  auto seq = studio::testdata::makeSequence(keys);
  seq.frames.resize(std::min<std::size_t>(seq.frames.size(), static_cast<std::size_t>(poses)));
  studio::Controller c;
  c.setLandmarks(seq.frames, "synthetic");
  c.runAction("capture continuous spatial");
  auto t0 = Clock::now();
  c.recordAll();
  const double captureMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  c.view.density = 1;
  c.selectPositions();  // every 100th pose
  c.view.density = 100;
  c.runAction("motion bspline 3");
  c.runAction("motion interpolate 3 centripetal");
  c.runAction("motion bezier");
  c.motions();
  std::printf("captured %zu poses in %.1f ms; %zu key positions; motions: bspline, interpolate, bezier\n",
              c.poseCount(), captureMs, c.keyCount());

  std::unique_ptr<render::OffscreenContext> ctx;
  try {
    ctx = std::make_unique<render::OffscreenContext>();
  } catch (const std::exception& e) {
    std::printf("no GL context: %s\n", e.what());
    return 1;
  }

  render::Renderer renderer;
  const int samples = argc > 4 ? std::atoi(argv[4]) : 4;
  render::Framebuffer fb(w, h, samples);
  std::printf("GL: %s, viewport %dx%d, %dx MSAA\n", ctx->description().c_str(), w, h, samples);
  c.resetView(render::View::kIso, double(w) / h);
  for (int density : {100, 10}) {
    for (bool object : {false, true}) {
      c.view.density = density;
      c.view.object = object;
      double sceneMs = 0, drawMs = 0;
      render::RenderStats stats;
      for (int f = 0; f < frames + 2; ++f) {
        const auto a = Clock::now();
        const render::Scene s = c.motionScene();
        const auto b = Clock::now();
        fb.bind();
        c.camera.orbit(2, 0, h);  // the user orbits: every frame differs
        stats = renderer.draw(s, c.camera, 0, 0, w, h);
        glFinish();
        const auto e = Clock::now();
        if (f < 2) continue;  // warm-up
        sceneMs += std::chrono::duration<double, std::milli>(b - a).count();
        drawMs += std::chrono::duration<double, std::milli>(e - b).count();
      }
      std::printf("density %3d%% frames%s: %6zu glyphs, %6zu line vertices, %zu draw calls: scene %.2f ms + draw %.2f ms = %.2f ms/frame (%.0f fps)\n",
                  density, object ? "+object" : "       ", stats.instances, stats.line_vertices, stats.draw_calls,
                  sceneMs / frames, drawMs / frames, (sceneMs + drawMs) / frames, 1000.0 * frames / (sceneMs + drawMs));
    }
  }
  return 0;
}
