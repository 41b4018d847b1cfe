#pragma once
// The texture-based slice renderer: the paper's own setting, reproduced faithfully.
// View-aligned slices through the 3D texture (planes perpendicular to the view direction,
// dx apart), composited front to back into an RGBA32F target with the "under" operator;
// each fragment is classified by the transfer function and opacity-corrected for the
// slice distance along its ray, and the clipping technique's per-fragment test (GLSL
// snippet + fixed-function state, render/clip/slice_techniques.h) decides visibility.
//
// The ray caster (render/ray_renderer.h) is the production path; this renderer is the
// reproduction and the comparison. Both are judged by the CPU reference.
#include <map>
#include <memory>
#include <vector>

#include "io/image_write.h"
#include "io/triangle_mesh.h"
#include "render/clip/clip_resources.h"
#include "render/clip/slice_techniques.h"
#include "render/gl/gl_util.h"
#include "render/render_report.h"
#include "render/scene.h"
#include "render/volume_data.h"
#include "render/volume_textures.h"

namespace incise {

// Meshes of the scene's procedural clip shapes (tessellated with `detail`) with the
// objects' transforms as poses, and, for voxel techniques, their voxelization on a grid
// over the data with the object's sdf spacing (or the data's finest spacing).
GlClipGeometry proceduralClipGeometry(const Scene& scene, const VolumeData& data, int detail = 96);

class SliceRenderer {
 public:
  SliceRenderer();  // needs a current GL 4.5 context
  ~SliceRenderer();
  SliceRenderer(const SliceRenderer&) = delete;
  SliceRenderer& operator=(const SliceRenderer&) = delete;

  ImageRGBA render(const Scene& scene, const VolumeData& data, const GlClipGeometry& clip,
                   RenderReport* report = nullptr);

 private:
  const gl::Program& program(const char* snippet);
  VolumeTextures textures_;
  std::map<std::string, gl::Program> programs_;
  std::map<ClipTechnique, std::unique_ptr<SliceClipTechnique>> techniques_;
  std::vector<std::unique_ptr<GpuMesh>> meshes_;
  uint64_t uploadedId_ = 0;
  gl::Framebuffer fbo_;
  gl::Texture colour_, depth_;
  int width_ = 0, height_ = 0;
  gl::VertexArray vao_;
};

}  // namespace incise
