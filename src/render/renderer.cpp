#include "dqm/render/renderer.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "dqm/render/mesh.hpp"
#include "gl.hpp"

namespace dqm::render {
namespace {

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec3 aColor;
layout(location = 3) in mat4 iModel;
layout(location = 7) in vec4 iColor;
uniform mat4 uViewProj;
uniform mat4 uView;
out vec3 vColor;
out vec3 vNormal;
void main() {
  gl_Position = uViewProj * (iModel * vec4(aPos, 1.0));
  vNormal = mat3(uView) * (mat3(iModel) * aNormal);
  vColor = mix(aColor, iColor.rgb, iColor.a);
}
)";
const char* kMeshFs = R"(#version 330 core
in vec3 vColor;
in vec3 vNormal;
out vec4 fragColor;
void main() {
  vec3 n = normalize(vNormal);
  // Headlight from above-front; two-sided so open or thin geometry is lit from both faces.
  float diffuse = abs(dot(n, normalize(vec3(0.3, 0.5, 1.0))));
  fragColor = vec4(vColor * (0.55 + 0.45 * diffuse), 1.0);
}
)";
const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aColor;
uniform mat4 uViewProj;
out vec3 vColor;
void main() {
  gl_Position = uViewProj * vec4(aPos, 1.0);
  vColor = aColor;
}
)";
const char* kLineFs = R"(#version 330 core
in vec3 vColor;
out vec4 fragColor;
void main() { fragColor = vec4(vColor, 1.0); }
)";

GLuint compile(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw RenderError(std::string("shader compile failed: ") + log);
  }
  return s;
}

GLuint link(const char* vs, const char* fs) {
  GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw RenderError(std::string("shader link failed: ") + log);
  }
  return p;
}

/// 20 floats per instance: model matrix (column-major) then color (rgb, mix).
using Instance = std::array<float, 20>;

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0, instances = 0;
  GLsizei index_count = 0;
  std::size_t capacity = 0;
  GLenum mode = GL_TRIANGLES;

  void create(const Mesh& m, GLenum primitive = GL_TRIANGLES) {
    mode = primitive;
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vbo);
    glGenBuffers(1, &ebo);
    glGenBuffers(1, &instances);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertices.size() * sizeof(Vertex)),
                 m.vertices.data(), GL_STATIC_DRAW);
    const auto stride = static_cast<GLsizei>(sizeof(Vertex));
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(Vertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(Vertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetof(Vertex, color)));
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
                 m.indices.data(), GL_STATIC_DRAW);
    index_count = static_cast<GLsizei>(m.indices.size());
    glBindBuffer(GL_ARRAY_BUFFER, instances);
    const auto istride = static_cast<GLsizei>(sizeof(Instance));
    for (GLuint k = 0; k < 5; ++k) {
      glEnableVertexAttribArray(3 + k);
      glVertexAttribPointer(3 + k, 4, GL_FLOAT, GL_FALSE, istride,
                            reinterpret_cast<const void*>(static_cast<std::size_t>(k) * 16));
      glVertexAttribDivisor(3 + k, 1);
    }
    glBindVertexArray(0);
  }
  void destroy() {
    if (!vao) return;
    glDeleteBuffers(1, &vbo);
    glDeleteBuffers(1, &ebo);
    glDeleteBuffers(1, &instances);
    glDeleteVertexArrays(1, &vao);
    vao = 0;
  }
  /// One instanced draw of every instance.
  bool draw(const std::vector<Instance>& inst) {
    if (inst.empty()) return false;
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, instances);
    const std::size_t bytes = inst.size() * sizeof(Instance);
    if (bytes > capacity) {
      capacity = bytes * 2;
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity), nullptr, GL_STREAM_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), inst.data());
    glDrawElementsInstanced(mode, index_count, GL_UNSIGNED_INT, nullptr,
                            static_cast<GLsizei>(inst.size()));
    glBindVertexArray(0);
    return true;
  }
};

Instance makeInstance(const Mat3& R, const Vec3& scale, const Vec3& d, Rgb color, float mix) {
  Instance out{};
  // Column-major 4x4: columns are R's columns times the per-axis scale, then d.
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      out[static_cast<std::size_t>(c * 4 + r)] = static_cast<float>(R(r, c) * scale[c]);
  out[15] = 1;
  for (int r = 0; r < 3; ++r) out[static_cast<std::size_t>(12 + r)] = static_cast<float>(d[r]);
  out[16] = static_cast<float>(color.r) / 255.f;
  out[17] = static_cast<float>(color.g) / 255.f;
  out[18] = static_cast<float>(color.b) / 255.f;
  out[19] = mix;
  return out;
}

void setMat(GLuint program, const char* name, const Mat4& M) {
  std::array<float, 16> f{};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) f[static_cast<std::size_t>(c * 4 + r)] = static_cast<float>(M(r, c));
  glUniformMatrix4fv(glGetUniformLocation(program, name), 1, GL_FALSE, f.data());
}

}  // namespace

struct Renderer::Impl {
  GLuint mesh_program = 0, line_program = 0;
  GpuMesh frame, frame_lines, object, cylinder, sphere;
  GLuint line_vao = 0, line_vbo = 0;
  std::size_t line_capacity = 0;
  std::vector<Instance> frames, objects, cylinders, spheres;
  std::vector<float> line_data;  // x y z r g b per vertex
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  if (!version) throw RenderError("Renderer: no current OpenGL context");
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33)
    throw RenderError(std::string("Renderer: OpenGL 3.3 needed, have ") + version);
  auto& m = *impl_;
  m.mesh_program = link(kMeshVs, kMeshFs);
  m.line_program = link(kLineVs, kLineFs);
  m.frame.create(makeFrame());
  {
    // Coordinate frames as three colored line segments: for dense scenes (see kLineFrames).
    Mesh lines;
    const Rgb cols[3] = {colors::kAxisX, colors::kAxisY, colors::kAxisZ};
    for (int a = 0; a < 3; ++a) {
      Vertex o, tip;
      o.normal = tip.normal = {0, 0, 1};
      o.color = tip.color = {static_cast<float>(cols[a].r) / 255.f, static_cast<float>(cols[a].g) / 255.f,
                             static_cast<float>(cols[a].b) / 255.f};
      tip.position[static_cast<std::size_t>(a)] = 1;
      lines.vertices.push_back(o);
      lines.vertices.push_back(tip);
      lines.indices.push_back(static_cast<std::uint32_t>(2 * a));
      lines.indices.push_back(static_cast<std::uint32_t>(2 * a + 1));
    }
    m.frame_lines.create(lines, GL_LINES);
  }
  m.object.create(makeHandObject());
  m.cylinder.create(makeCylinder(1.f, 1.f, 16));
  m.sphere.create(makeSphere(1.f, 16, 10));
  glGenVertexArrays(1, &m.line_vao);
  glGenBuffers(1, &m.line_vbo);
  glBindVertexArray(m.line_vao);
  glBindBuffer(GL_ARRAY_BUFFER, m.line_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);
}

Renderer::~Renderer() {
  auto& m = *impl_;
  m.frame.destroy();
  m.frame_lines.destroy();
  m.object.destroy();
  m.cylinder.destroy();
  m.sphere.destroy();
  glDeleteBuffers(1, &m.line_vbo);
  glDeleteVertexArrays(1, &m.line_vao);
  glDeleteProgram(m.mesh_program);
  glDeleteProgram(m.line_program);
}

RenderStats Renderer::draw(const Scene& scene, const OrbitCamera& camera, int x, int y, int width,
                           int height) {
  auto& m = *impl_;
  RenderStats stats;
  m.frames.clear();
  m.objects.clear();
  m.cylinders.clear();
  m.spheres.clear();
  m.line_data.clear();

  const double L = scene.effectiveGlyphLength();
  auto pushLineVertex = [&](const Vec3& p, Rgb c) {
    m.line_data.insert(m.line_data.end(),
                      {static_cast<float>(p.x()), static_cast<float>(p.y()),
                       static_cast<float>(p.z()), static_cast<float>(c.r) / 255.f,
                       static_cast<float>(c.g) / 255.f, static_cast<float>(c.b) / 255.f});
  };
  auto addGlyph = [&](const PoseLayer& layer, const RigidTransform& T, Rgb color, bool selected) {
    const double s = L * layer.glyph_scale * (selected ? 1.25 : 1.0);
    const float frameMix = selected || layer.tint_frames ? 1.f : 0.f;
    switch (layer.glyph) {
      case Glyph::kNone: break;
      case Glyph::kFrame:
        m.frames.push_back(makeInstance(T.R, Vec3::Constant(s), T.d, color, frameMix));
        break;
      case Glyph::kObject:
        m.objects.push_back(makeInstance(T.R, Vec3::Constant(s), T.d, color, 1.f));
        break;
      case Glyph::kFrameAndObject:
        m.frames.push_back(makeInstance(T.R, Vec3::Constant(s * 1.2), T.d, color, frameMix));
        m.objects.push_back(makeInstance(T.R, Vec3::Constant(s), T.d, color, 1.f));
        break;
      case Glyph::kCylinder: {
        const double len = layer.limb_length > 0 ? layer.limb_length : 4 * L;
        const double r = 0.08 * s;
        m.cylinders.push_back(makeInstance(T.R, Vec3(r, len, r), T.d, color, 1.f));
        break;
      }
      case Glyph::kPoint:
        m.spheres.push_back(makeInstance(T.R, Vec3::Constant(0.2 * s), T.d, color, 1.f));
        break;
    }
  };

  for (std::size_t li = 0; li < scene.layers.size(); ++li) {
    const PoseLayer& layer = scene.layers[li];
    if (layer.glyphs)
      for (std::size_t i : densityIndices(layer.poses.size(), layer.full_density ? 1.0 : scene.density))
        addGlyph(layer, layer.poses[i], layer.color, false);
    if (layer.trajectory && layer.poses.size() >= 2)
      for (std::size_t i = 0; i + 1 < layer.poses.size(); ++i) {
        pushLineVertex(layer.poses[i].d, layer.color);
        pushLineVertex(layer.poses[i + 1].d, layer.color);
      }
  }
  if (scene.selected && scene.selected->layer < scene.layers.size()) {
    const PoseLayer& layer = scene.layers[scene.selected->layer];
    if (scene.selected->pose < layer.poses.size()) {
      PoseLayer shown = layer;
      if (shown.glyph == Glyph::kNone) shown.glyph = Glyph::kFrame;
      addGlyph(shown, layer.poses[scene.selected->pose], colors::kSelected, true);
    }
  }
  for (const auto& line : scene.lines) {
    if (line.strip) {
      for (std::size_t i = 0; i + 1 < line.points.size(); ++i) {
        pushLineVertex(line.points[i], line.color);
        pushLineVertex(line.points[i + 1], line.color);
      }
    } else {
      for (std::size_t i = 0; i + 1 < line.points.size(); i += 2) {
        pushLineVertex(line.points[i], line.color);
        pushLineVertex(line.points[i + 1], line.color);
      }
    }
  }

  glViewport(x, y, width, height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(x, y, width, height);
  const Rgb bg = scene.background();
  glClearColor(static_cast<float>(bg.r) / 255.f, static_cast<float>(bg.g) / 255.f,
               static_cast<float>(bg.b) / 255.f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);

  const double aspect = static_cast<double>(width) / std::max(height, 1);
  const Mat4 view = camera.viewMatrix();
  const Mat4 viewProj = camera.projectionMatrix(aspect) * view;
  glUseProgram(m.mesh_program);
  setMat(m.mesh_program, "uViewProj", viewProj);
  setMat(m.mesh_program, "uView", view);
  // Dense scenes draw frames as lines (6 vertices instead of ~500 per frame): software GL stays
  // interactive and the picture at that density is a field of axes either way.
  glLineWidth(std::max(1.f, static_cast<float>(height) / 500.f));
  while (glGetError() != GL_NO_ERROR) {
  }
  stats.line_frames = m.frames.size() > kLineFrames;
  if ((stats.line_frames ? m.frame_lines : m.frame).draw(m.frames)) ++stats.draw_calls;
  if (m.object.draw(m.objects)) ++stats.draw_calls;
  if (m.cylinder.draw(m.cylinders)) ++stats.draw_calls;
  if (m.sphere.draw(m.spheres)) ++stats.draw_calls;
  stats.instances = m.frames.size() + m.objects.size() + m.cylinders.size() + m.spheres.size();

  if (!m.line_data.empty()) {
    glUseProgram(m.line_program);
    setMat(m.line_program, "uViewProj", viewProj);
    glBindVertexArray(m.line_vao);
    glBindBuffer(GL_ARRAY_BUFFER, m.line_vbo);
    const std::size_t bytes = m.line_data.size() * sizeof(float);
    if (bytes > m.line_capacity) {
      m.line_capacity = bytes * 2;
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.line_capacity), nullptr,
                   GL_STREAM_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), m.line_data.data());
    // Wide lines are allowed in a (non forward-compatible) core context; ignore refusal.
    glLineWidth(std::max(2.f, static_cast<float>(height) / 360.f));
    while (glGetError() != GL_NO_ERROR) {
    }
    stats.line_vertices = m.line_data.size() / 6;
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(stats.line_vertices));
    glBindVertexArray(0);
    ++stats.draw_calls;
  }
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
  return stats;
}

}  // namespace dqm::render
