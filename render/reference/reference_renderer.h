#pragma once
// The CPU reference renderer: the ground truth every GL technique is compared against.
// Same camera, transfer function, optical model and integration scheme as the GL ray
// caster (render/ray_integration.h), in double precision, with a finer step and exact
// clip intervals (analytic shapes in closed form, meshes by ray-mesh intersection).
#include <functional>
#include <vector>

#include "io/image_write.h"
#include "render/render_report.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise {

// Inside intervals of the clip object(s) along a ray, sorted and disjoint.
using ClipIntervalFn =
    std::function<std::vector<ClipInterval>(const glm::dvec3& o, const glm::dvec3& d, double t0, double t1)>;

struct ReferenceOptions {
  double stepMm = 0.0;         // 0: a quarter of the scene's step
  double earlyTermination = 0.0;
  int threads = 0;             // 0: hardware concurrency
};

// Exact clip intervals of a scene's procedural clip objects, combined as the scene says.
// Objects without a procedural shape must be given by `extra` (mesh intervals).
ClipIntervalFn analyticClipIntervals(const ClipSettings& clip);

class ReferenceRenderer {
 public:
  explicit ReferenceRenderer(ReferenceOptions options = {}) : options_(options) {}
  // Renders `scene` over `data`. `clipFn` gives the inside intervals of the clip geometry
  // (null: analytic shapes of the scene, or no clipping).
  ImageRGBA render(const Scene& scene, const VolumeData& data, RenderReport* report = nullptr,
                   ClipIntervalFn clipFn = nullptr) const;

  // One ray, for tests: premultiplied colour and final transmittance.
  struct RayResult {
    glm::dvec3 colour{0.0};
    double transmittance = 1.0;
  };
  RayResult traceRay(const Scene& scene, const VolumeData& data, const glm::dvec3& o, const glm::dvec3& d,
                     double tStart, const ClipIntervalFn& clipFn) const;

 private:
  ReferenceOptions options_;
};

// Ray / volume-extent intersection (voxel cells, index in [-0.5, dim - 0.5]).
bool intersectVolume(const Grid& grid, const glm::dvec3& o, const glm::dvec3& d, double& t0, double& t1);

}  // namespace incise
