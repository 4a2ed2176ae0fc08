// dqmotion render: the OpenGL 3.3 core renderer of a Scene (instanced glyphs, polylines).
//
// A Renderer needs a current OpenGL >= 3.3 core context (a window's, or OffscreenContext's) for its
// whole life; it draws into whatever framebuffer is bound. Glyphs of one kind are drawn with ONE
// instanced call (per-instance model matrix and color), so tens of thousands of poses stay
// interactive.
#pragma once

#include <cstddef>
#include <memory>

#include "dqm/render/camera.hpp"
#include "dqm/render/image.hpp"
#include "dqm/render/scene.hpp"

namespace dqm::render {

/// Above this many coordinate frames in one picture they are drawn as line segments.
inline constexpr std::size_t kLineFrames = 2000;

struct RenderStats {
  std::size_t instances = 0;   ///< glyph instances drawn
  bool line_frames = false;     ///< frames drawn as lines (more than kLineFrames of them)
  std::size_t draw_calls = 0;
  std::size_t line_vertices = 0;
};

class Renderer {
 public:
  Renderer();  ///< compiles shaders, uploads meshes; throws RenderError without GL 3.3
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Clear the viewport (x, y, w, h in GL window coordinates, origin bottom-left) to the scene's
  /// background and draw the scene.
  RenderStats draw(const Scene& scene, const OrbitCamera& camera, int x, int y, int width,
                   int height);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A headless GL 3.3 core context: EGL on Mesa's surfaceless platform (no display needed), falling
/// back to EGL's default display with a pbuffer. Rendering goes to a multisampled framebuffer object.
class OffscreenContext {
 public:
  /// Throws RenderError (with EGL's reason) when no context can be made.
  OffscreenContext();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;
  void makeCurrent();
  /// "GL_VERSION / GL_RENDERER" of the context.
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// An offscreen framebuffer (4x multisampled color + depth, resolved for read-back) in the
/// current context.
class Framebuffer {
 public:
  Framebuffer(int width, int height, int samples = 4);
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;
  void bind();  ///< render into it (sets the viewport)
  Image read();  ///< resolve and read back (rows top to bottom)
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_, samples_;
  unsigned ms_fbo_ = 0, ms_color_ = 0, ms_depth_ = 0, fbo_ = 0, color_ = 0;
};

/// Render a scene to an image headlessly: one OffscreenContext + Renderer, reused across calls.
class OffscreenRenderer {
 public:
  OffscreenRenderer();  ///< throws RenderError when no GL context can be made
  ~OffscreenRenderer();
  Image render(const Scene& scene, const OrbitCamera& camera, int width, int height);
  RenderStats lastStats() const { return stats_; }
  std::string description() const;

 private:
  std::unique_ptr<OffscreenContext> context_;
  std::unique_ptr<Renderer> renderer_;
  RenderStats stats_;
};

}  // namespace dqm::render
