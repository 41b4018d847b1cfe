#pragma once
// The CPU reference renderer: the ground truth every GL technique is compared against.
// Same camera, transfer function, optical model (render/optical_model.h) and step
// scheme (render/step_scheme.h) as the GL ray caster, in double precision, with a
// finer step and exact clip geometry (analytic shapes in closed form, meshes by
// ray-mesh intersection).
//
// Two modes (issue 11), two numbers: ReferenceMode::Exact judges with the exact geometry
// (analytic shapes, the exact segment boundary, the mesh as given) and the transfer
// function in closed form; GL against it is the representation error. ReferenceMode::
// SameRepresentation evaluates what the GL technique evaluates - the clip texture on its
// grid sampled as GL samples it (render/reference/same_representation.h), the tessellated
// meshes, the 4096-entry transfer table, the precomputed gradient texture - in double;
// GL against it is the implementation error (float rounding).
#include <functional>
#include <vector>

#include "io/image_write.h"
#include "io/triangle_mesh.h"
#include "render/render_report.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise {

// The exact clip geometry of a scene, as the reference needs it.
// The GL renderers' transfer table (render/common/volume_textures.h kTransferTableSize;
// the matrix test asserts they agree), sampled linearly at u (n - 1).
inline constexpr int kReferenceTransferTableSize = 4096;

struct ClipGeometry {
  // Inside intervals along a ray (sorted, disjoint, with surface normals at the ends).
  std::function<std::vector<ClipInterval>(const glm::dvec3& o, const glm::dvec3& d, double t0, double t1)> inside;
  // Signed distance of the combined clip object (mm, < 0 inside); null when unknown
  // (then the impregnation model has no layer to work with).
  std::function<double(const glm::dvec3&)> distance;
  // Unit outward gradient of `distance` (the impregnation normal); null: central
  // differences of `distance` with h = 1e-3 mm.
  std::function<glm::dvec3(const glm::dvec3&)> distanceNormal;
  explicit operator bool() const { return bool(inside); }
};

// Clip geometry of the scene's procedural shapes and the given meshes (in world mm),
// combined as the scene says (union / intersection of insides).
ClipGeometry exactClipGeometry(const ClipSettings& clip, const std::vector<TriangleMesh>& meshes = {});

struct ReferenceOptions {
  double stepMm = 0.0;  // 0: the scene's reference step (or a quarter of its step)
  double earlyTermination = 0.0;
  int threads = 0;  // 0: hardware concurrency
  // SameRepresentation: the transfer table and (with shading.precomputed_gradients) the
  // gradient texture as GL samples them; the clip geometry is the caller's
  // (sameRepresentationClipGeometry). Exact: closed-form transfer function and gradients.
  ReferenceMode mode = ReferenceMode::Exact;
};

class ReferenceRenderer {
 public:
  explicit ReferenceRenderer(ReferenceOptions options = {}) : options_(options) {}
  // Renders `scene` over `data`; `clip` null: the scene's procedural shapes (or none).
  ImageRGBA render(const Scene& scene, const VolumeData& data, RenderReport* report = nullptr,
                   ClipGeometry clip = {}) const;

  // One ray, for tests: premultiplied colour and final transmittance.
  struct RayResult {
    glm::dvec3 colour{0.0};
    double transmittance = 1.0;
  };
  RayResult traceRay(const Scene& scene, const VolumeData& data, const glm::dvec3& o, const glm::dvec3& d,
                     double tStart, const ClipGeometry& clip) const;

  // What the mode samples instead of the closed forms (built once per render).
  struct Samplers;

 private:
  RayResult trace(const Scene& scene, const VolumeData& data, const glm::dvec3& o, const glm::dvec3& d, double tStart,
                  const ClipGeometry& clip, const Samplers& smp) const;
  // Fading (ClipSettings::fadeWidthMm) and the exploded view (explodeOffsetMm): volume
  // shading only, no clip-surface models.
  RayResult traceFadedOrExploded(const Scene& scene, const VolumeData& data, const glm::dvec3& o, const glm::dvec3& d,
                                 double tStart, const ClipGeometry& clip, const Samplers& smp) const;
  ReferenceOptions options_;
};

// Ray / volume-extent intersection (voxel cells, index in [-0.5, dim - 0.5]).
bool intersectVolume(const Grid& grid, const glm::dvec3& o, const glm::dvec3& d, double& t0, double& t1);

}  // namespace incise
