#include "app/viewer/canvas.h"

#include <cmath>
#include <numbers>

#include "render/gl/gl_util.h"

namespace incise::viewer {

namespace {

constexpr const char* kVertex = R"(
layout(location = 0) in vec2 aPos;
layout(location = 1) in vec2 aUv;
layout(location = 2) in vec4 aColour;
uniform vec2 uViewport;
out vec2 vUv;
out vec4 vColour;
void main() {
  gl_Position = vec4(aPos.x / uViewport.x * 2.0 - 1.0, 1.0 - aPos.y / uViewport.y * 2.0, 0.0, 1.0);
  vUv = aUv;
  vColour = aColour;
}
)";

// uMode 0: solid colour, or the colour with the atlas coverage as alpha (uv >= 0);
// uMode 1: an opaque image.
constexpr const char* kFragment = R"(
in vec2 vUv;
in vec4 vColour;
uniform sampler2D uTexture;
uniform int uMode;
out vec4 fragColour;
void main() {
  if (uMode == 1) {
    fragColour = vec4(texture(uTexture, vUv).rgb, 1.0);
  } else if (vUv.x < 0.0) {
    fragColour = vColour;
  } else {
    fragColour = vec4(vColour.rgb, vColour.a * texture(uTexture, vUv).r);
  }
}
)";

}  // namespace

Canvas::Canvas(std::shared_ptr<const GlyphAtlas> atlas) : atlas_(std::move(atlas)) {
  gl::ProgramDesc desc;
  desc.vertex = "viewer_canvas.vert";
  desc.fragment = "viewer_canvas.frag";
  desc.label = "viewer canvas";
  program_ = gl::Program::build(desc, [](const std::string& name) -> const char* {
    if (name == "viewer_canvas.vert") return kVertex;
    if (name == "viewer_canvas.frag") return kFragment;
    return nullptr;
  });
  const auto& g = gl::fn();
  vao_ = gl::VertexArray::create();
  vbo_ = gl::Buffer::create();
  g.glBindVertexArray(vao_.id());
  g.glBindBuffer(GL_ARRAY_BUFFER, vbo_.id());
  g.glEnableVertexAttribArray(0);
  g.glEnableVertexAttribArray(1);
  g.glEnableVertexAttribArray(2);
  g.glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(0));
  g.glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(2 * sizeof(float)));
  g.glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(4 * sizeof(float)));
  g.glBindVertexArray(0);
  if (atlas_) {
    atlasTexture_ = gl::Texture::create();
    g.glBindTexture(GL_TEXTURE_2D, atlasTexture_.id());
    g.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    g.glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, atlas_->width(), atlas_->height(), 0, GL_RED, GL_UNSIGNED_BYTE,
                   atlas_->pixels().data());
    g.glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  gl::checkGlError("viewer canvas setup");
}

void Canvas::begin(int width, int height) {
  width_ = std::max(1, width);
  height_ = std::max(1, height);
  tris_.clear();
  lines_.clear();
}

void Canvas::draw(const std::vector<Vertex>& verts, GLenum mode, int programMode, GLuint tex) {
  if (verts.empty()) return;
  const auto& g = gl::fn();
  program_.use();
  g.glUniform2f(program_.uniform("uViewport"), float(width_), float(height_));
  g.glUniform1i(program_.uniform("uMode"), programMode);
  g.glUniform1i(program_.uniform("uTexture"), 0);
  g.glActiveTexture(GL_TEXTURE0);
  g.glBindTexture(GL_TEXTURE_2D, tex);
  g.glBindVertexArray(vao_.id());
  g.glBindBuffer(GL_ARRAY_BUFFER, vbo_.id());
  g.glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(verts.size() * sizeof(Vertex)), verts.data(), GL_STREAM_DRAW);
  g.glDrawArrays(mode, 0, GLsizei(verts.size()));
  g.glBindVertexArray(0);
}

void Canvas::image(GLuint tex, double x, double y, double w, double h, bool topRowFirst, bool nearest, double rowFrom,
                   double rowTo) {
  const auto& g = gl::fn();
  g.glBindTexture(GL_TEXTURE_2D, tex);
  g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, nearest ? GL_NEAREST : GL_LINEAR);
  g.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, nearest ? GL_NEAREST : GL_LINEAR);
  // Rows rowFrom..rowTo (fractions of the image from its top) fill the rectangle.
  const float t0 = float(rowFrom), t1 = float(rowTo);
  const float v0 = topRowFirst ? t0 : 1.f - t0, v1 = topRowFirst ? t1 : 1.f - t1;
  const float X0 = float(x), Y0 = float(y), X1 = float(x + w), Y1 = float(y + h);
  const std::vector<Vertex> q = {{X0, Y0, 0, v0, 1, 1, 1, 1}, {X1, Y0, 1, v0, 1, 1, 1, 1}, {X1, Y1, 1, v1, 1, 1, 1, 1},
                                 {X0, Y0, 0, v0, 1, 1, 1, 1}, {X1, Y1, 1, v1, 1, 1, 1, 1}, {X0, Y1, 0, v1, 1, 1, 1, 1}};
  g.glDisable(GL_BLEND);
  draw(q, GL_TRIANGLES, 1, tex);
}

void Canvas::rect(double x, double y, double w, double h, const glm::vec4& c) {
  const float X0 = float(x), Y0 = float(y), X1 = float(x + w), Y1 = float(y + h);
  for (auto [px, py] : {std::pair{X0, Y0}, {X1, Y0}, {X1, Y1}, {X0, Y0}, {X1, Y1}, {X0, Y1}})
    tris_.push_back({px, py, -1, -1, c.r, c.g, c.b, c.a});
}

void Canvas::line(glm::dvec2 a, glm::dvec2 b, const glm::vec4& c) {
  lines_.push_back({float(a.x) + 0.5f, float(a.y) + 0.5f, -1, -1, c.r, c.g, c.b, c.a});
  lines_.push_back({float(b.x) + 0.5f, float(b.y) + 0.5f, -1, -1, c.r, c.g, c.b, c.a});
}

void Canvas::circle(glm::dvec2 centre, double radius, const glm::vec4& c, int segments) {
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * std::numbers::pi * i / segments, a1 = 2.0 * std::numbers::pi * (i + 1) / segments;
    line(centre + radius * glm::dvec2(std::cos(a0), std::sin(a0)),
         centre + radius * glm::dvec2(std::cos(a1), std::sin(a1)), c);
  }
}

void Canvas::frame(double x, double y, double w, double h, const glm::vec4& c) {
  line({x, y}, {x + w, y}, c);
  line({x + w, y}, {x + w, y + h}, c);
  line({x + w, y + h}, {x, y + h}, c);
  line({x, y + h}, {x, y}, c);
}

double Canvas::text(double x, double y, const std::string& utf8, const glm::vec4& c) {
  if (!atlas_) return 0.0;
  const double start = x;
  const float iw = 1.0f / float(atlas_->width()), ih = 1.0f / float(atlas_->height());
  for (char32_t cp : decodeUtf8(utf8)) {
    const Glyph& gl = atlas_->glyph(cp);
    if (gl.w > 0 && gl.h > 0) {
      const float X0 = float(std::round(x) + gl.bearingX), Y0 = float(std::round(y) - gl.bearingY);
      const float X1 = X0 + float(gl.w), Y1 = Y0 + float(gl.h);
      const float u0 = float(gl.x) * iw, v0 = float(gl.y) * ih, u1 = float(gl.x + gl.w) * iw,
                  v1 = float(gl.y + gl.h) * ih;
      const Vertex q[6] = {{X0, Y0, u0, v0, c.r, c.g, c.b, c.a}, {X1, Y0, u1, v0, c.r, c.g, c.b, c.a},
                           {X1, Y1, u1, v1, c.r, c.g, c.b, c.a}, {X0, Y0, u0, v0, c.r, c.g, c.b, c.a},
                           {X1, Y1, u1, v1, c.r, c.g, c.b, c.a}, {X0, Y1, u0, v1, c.r, c.g, c.b, c.a}};
      tris_.insert(tris_.end(), q, q + 6);
    }
    x += gl.advance;
  }
  return x - start;
}

void Canvas::flush() {
  const auto& g = gl::fn();
  g.glEnable(GL_BLEND);
  g.glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  draw(tris_, GL_TRIANGLES, 0, atlasTexture_.id());
  draw(lines_, GL_LINES, 0, atlasTexture_.id());
  g.glDisable(GL_BLEND);
  tris_.clear();
  lines_.clear();
}

}  // namespace incise::viewer
