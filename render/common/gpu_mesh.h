#pragma once
// A clip mesh on the GPU: positions (world mm, float) and indices, drawn with a model
// transform so moving, rotating or scaling a clip object re-uploads nothing.
#include <vector>

#include <glm/glm.hpp>

#include "io/triangle_mesh.h"
#include "render/gl/handles.h"

namespace incise {

class GpuMesh {
 public:
  GpuMesh() = default;
  explicit GpuMesh(const TriangleMesh& mesh);  // needs a current context
  void draw() const;                           // glDrawElements of all triangles
  GLsizei indexCount() const { return count_; }
  // The uploaded (float) vertices, object space (DepthLayers projects them for the pixels the
  // mesh can cover).
  const std::vector<glm::vec3>& positions() const { return positions_; }

 private:
  gl::VertexArray vao_;
  gl::Buffer vbo_, ibo_;
  GLsizei count_ = 0;
  std::vector<glm::vec3> positions_;
};

}  // namespace incise
