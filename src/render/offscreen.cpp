// Headless rendering: EGL context (Mesa surfaceless platform, else the default display with a
// pbuffer) + a multisampled framebuffer object read back to an Image.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <string>

#include "dqm/render/renderer.hpp"
#include "gl.hpp"

namespace dqm::render {
namespace {
std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    default: return "EGL error " + std::to_string(e);
  }
}
}  // namespace

struct OffscreenContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;
};

OffscreenContext::OffscreenContext() : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  std::string why;
  auto tryDisplay = [&](EGLDisplay d, bool pbuffer) -> bool {
    if (d == EGL_NO_DISPLAY) return false;
    EGLint major = 0, minor = 0;
    if (!eglInitialize(d, &major, &minor)) {
      why += " eglInitialize: " + eglErrorName(eglGetError()) + ";";
      return false;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      why += " eglBindAPI(OpenGL): " + eglErrorName(eglGetError()) + ";";
      eglTerminate(d);
      return false;
    }
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, pbuffer ? EGL_PBUFFER_BIT : 0,
                                    EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    eglChooseConfig(d, configAttribs, &config, 1, &count);
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext c = eglCreateContext(d, count > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT,
                                    contextAttribs);
    if (c == EGL_NO_CONTEXT) {
      why += " eglCreateContext(3.3 core): " + eglErrorName(eglGetError()) + ";";
      eglTerminate(d);
      return false;
    }
    EGLSurface s = EGL_NO_SURFACE;
    if (pbuffer && count > 0) {
      const EGLint pb[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
      s = eglCreatePbufferSurface(d, config, pb);
    }
    if (!eglMakeCurrent(d, s, s, c)) {
      why += " eglMakeCurrent: " + eglErrorName(eglGetError()) + ";";
      if (s != EGL_NO_SURFACE) eglDestroySurface(d, s);
      eglDestroyContext(d, c);
      eglTerminate(d);
      return false;
    }
    m.display = d;
    m.context = c;
    m.surface = s;
    return true;
  };

  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  bool ok = false;
  if (getPlatformDisplay)
    ok = tryDisplay(getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                    false);
  if (!ok) ok = tryDisplay(eglGetDisplay(EGL_DEFAULT_DISPLAY), true);
  if (!ok) throw RenderError("no headless OpenGL 3.3 context (EGL):" + why);
}

OffscreenContext::~OffscreenContext() {
  auto& m = *impl_;
  if (m.display == EGL_NO_DISPLAY) return;
  eglMakeCurrent(m.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (m.surface != EGL_NO_SURFACE) eglDestroySurface(m.display, m.surface);
  eglDestroyContext(m.display, m.context);
  eglTerminate(m.display);
}

void OffscreenContext::makeCurrent() {
  auto& m = *impl_;
  eglBindAPI(EGL_OPENGL_API);
  if (!eglMakeCurrent(m.display, m.surface, m.surface, m.context))
    throw RenderError("eglMakeCurrent: " + eglErrorName(eglGetError()));
}

std::string OffscreenContext::description() const {
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(v ? v : "?") + " / " + (r ? r : "?");
}

Framebuffer::Framebuffer(int width, int height, int samples)
    : width_(width), height_(height), samples_(samples) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw RenderError("Framebuffer: bad size " + std::to_string(width) + "x" +
                      std::to_string(height));
  GLint maxSamples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
  samples_ = std::clamp(samples_, 0, static_cast<int>(maxSamples));
  glGenFramebuffers(1, &ms_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo_);
  glGenRenderbuffers(1, &ms_color_);
  glBindRenderbuffer(GL_RENDERBUFFER, ms_color_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, ms_color_);
  glGenRenderbuffers(1, &ms_depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, ms_depth_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, ms_depth_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("multisampled framebuffer incomplete");
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glGenRenderbuffers(1, &color_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("resolve framebuffer incomplete");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

Framebuffer::~Framebuffer() {
  glDeleteFramebuffers(1, &ms_fbo_);
  glDeleteFramebuffers(1, &fbo_);
  glDeleteRenderbuffers(1, &ms_color_);
  glDeleteRenderbuffers(1, &ms_depth_);
  glDeleteRenderbuffers(1, &color_);
}

void Framebuffer::bind() {
  glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo_);
  glViewport(0, 0, width_, height_);
}

Image Framebuffer::read() {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, ms_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgba.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  // GL rows run bottom to top; Image rows top to bottom.
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  for (int y = 0; y < height_ / 2; ++y)
    std::swap_ranges(img.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)),
                     img.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y + 1)),
                     img.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(height_ - 1 - y)));
  return img;
}

OffscreenRenderer::OffscreenRenderer()
    : context_(std::make_unique<OffscreenContext>()), renderer_(std::make_unique<Renderer>()) {}

OffscreenRenderer::~OffscreenRenderer() {
  context_->makeCurrent();
  renderer_.reset();
}

Image OffscreenRenderer::render(const Scene& scene, const OrbitCamera& camera, int width,
                                int height) {
  context_->makeCurrent();
  Framebuffer fb(width, height);
  fb.bind();
  stats_ = renderer_->draw(scene, camera, 0, 0, width, height);
  return fb.read();
}

std::string OffscreenRenderer::description() const { return context_->description(); }

}  // namespace dqm::render
