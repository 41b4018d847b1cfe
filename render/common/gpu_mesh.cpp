#include "render/common/gpu_mesh.h"

#include <vector>

#include "render/gl/gl_util.h"

namespace incise {

GpuMesh::GpuMesh(const TriangleMesh& mesh) {
  const auto& g = gl::fn();
  std::vector<float> pos;
  pos.reserve(mesh.vertices.size() * 3);
  positions_.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) {
    pos.push_back(float(v.x));
    pos.push_back(float(v.y));
    pos.push_back(float(v.z));
    positions_.emplace_back(float(v.x), float(v.y), float(v.z));
  }
  std::vector<uint32_t> idx;
  idx.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) idx.insert(idx.end(), t.begin(), t.end());
  vao_ = gl::VertexArray::create();
  vbo_ = gl::Buffer::create();
  ibo_ = gl::Buffer::create();
  g.glBindVertexArray(vao_.id());
  g.glBindBuffer(GL_ARRAY_BUFFER, vbo_.id());
  g.glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(pos.size() * sizeof(float)), pos.data(), GL_STATIC_DRAW);
  g.glEnableVertexAttribArray(0);
  g.glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  g.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo_.id());
  g.glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * sizeof(uint32_t)), idx.data(), GL_STATIC_DRAW);
  g.glBindVertexArray(0);
  count_ = GLsizei(idx.size());
  gl::checkGlError("upload clip mesh");
}

void GpuMesh::draw() const {
  const auto& g = gl::fn();
  g.glBindVertexArray(vao_.id());
  g.glDrawElements(GL_TRIANGLES, count_, GL_UNSIGNED_INT, nullptr);
  g.glBindVertexArray(0);
}

}  // namespace incise
