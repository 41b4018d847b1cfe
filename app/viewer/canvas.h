#pragma once
// The window's own 2D drawing in GL (no toolkit): images (the 3D view, the slice pane),
// filled rectangles, lines and FreeType text from a glyph atlas, in window pixels with
// y = 0 at the top. Primitives are queued and drawn by flush() in one call per kind.
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "app/viewer/glyph_atlas.h"
#include "render/gl/handles.h"
#include "render/gl/program.h"

namespace incise::viewer {

class Canvas {
 public:
  // Needs a current GL context; `atlas` may be null (then text is not drawn).
  explicit Canvas(std::shared_ptr<const GlyphAtlas> atlas);
  const GlyphAtlas* atlas() const { return atlas_.get(); }

  // Starts a frame on a window of width x height pixels.
  void begin(int width, int height);
  // Draws texture `tex` (RGBA) into the rectangle now; row 0 of the texture is the top
  // of the image when `topRowFirst`. `nearest`: texel-exact when the sizes match. Only the
  // rows from `rowFrom` to `rowTo` (fractions of the image's height from its top) when given.
  void image(GLuint tex, double x, double y, double w, double h, bool topRowFirst, bool nearest, double rowFrom = 0.0,
             double rowTo = 1.0);
  void rect(double x, double y, double w, double h, const glm::vec4& rgba);
  void line(glm::dvec2 a, glm::dvec2 b, const glm::vec4& rgba);
  void circle(glm::dvec2 centre, double radius, const glm::vec4& rgba, int segments = 48);
  void frame(double x, double y, double w, double h, const glm::vec4& rgba);  // outline
  // Text with its baseline at y; returns the advance width.
  double text(double x, double y, const std::string& utf8, const glm::vec4& rgba);
  double textWidth(const std::string& utf8) const { return atlas_ ? atlas_->measure(utf8) : 0.0; }
  int lineHeight() const { return atlas_ ? atlas_->lineHeight() : 14; }
  int ascender() const { return atlas_ ? atlas_->ascender() : 11; }
  void flush();

 private:
  struct Vertex {
    float x, y, u, v, r, g, b, a;
  };
  void draw(const std::vector<Vertex>& verts, GLenum mode, int programMode, GLuint tex);
  std::shared_ptr<const GlyphAtlas> atlas_;
  gl::Program program_;
  gl::Texture atlasTexture_;
  gl::VertexArray vao_;
  gl::Buffer vbo_;
  int width_ = 1, height_ = 1;
  std::vector<Vertex> tris_, lines_;
};

}  // namespace incise::viewer
