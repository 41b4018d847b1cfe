#include "app/viewer/picking.h"

#include <cmath>

#include "render/step_scheme.h"

namespace incise::viewer {

std::optional<PickResult> pickRay(const Scene& scene, const VolumeData& data, const ClipGeometry& clip,
                                  const glm::dvec3& origin, const glm::dvec3& dir, PickOptions options) {
  double t0 = 0.0, t1 = 0.0;
  if (!intersectVolume(data.grid, origin, dir, t0, t1)) return std::nullopt;
  t0 = std::max(t0, scene.camera.nearT(dir));
  if (!(t1 > t0)) return std::nullopt;
  // Visible intervals: the volume extent less the clip object's inside (cut) or within it (probe).
  std::vector<ClipInterval> visible{{t0, t1}};
  if (clip && scene.clip.enabled()) {
    const auto inside = clip.inside(origin, dir, t0, t1);
    visible = scene.clip.mode == ClipMode::Cut ? intervalComplement(inside, t0, t1) : inside;
  }
  const double dx = options.stepMm > 0.0 ? options.stepMm : scene.render.stepMm;
  double transmittance = 1.0;
  std::optional<PickResult> hit;
  for (const auto& iv : visible) {
    forEachStep(iv.t0, iv.t1, dx, [&](double t, double ds) {
      const glm::dvec3 p = origin + t * dir;
      const glm::dvec3 index = data.grid.toIndex(p);
      double tau = scene.tf.at(data.sample(index)).tau;
      const int label = data.labels ? data.labelAt(index) : 0;
      if (const SegmentStyle* st = scene.styleOf(label)) {
        if (st->visibility == SegmentVisibility::Clipped)
          tau = 0.0;
        else if (st->visibility == SegmentVisibility::Ghosted)
          tau *= st->ghostOpacity;
        if (st->tf && st->visibility != SegmentVisibility::Clipped) {
          tau = st->tf->at(data.sample(index)).tau;
          if (st->visibility == SegmentVisibility::Ghosted) tau *= st->ghostOpacity;
        }
      }
      transmittance *= std::exp(-tau * ds);
      if (1.0 - transmittance >= options.threshold) {
        PickResult r;
        r.point = p;
        r.t = t;
        r.label = label;
        if (data.labels && label != 0) r.name = data.labels->nameOf(label);
        hit = r;
        return false;
      }
      return true;
    });
    if (hit) break;
  }
  return hit;
}

std::optional<PickResult> pickPixel(const Scene& scene, const VolumeData& data, const ClipGeometry& clip, double px,
                                    double py, int width, int height, PickOptions options) {
  glm::dvec3 o, d;
  scene.camera.ray(px, py, width, height, o, d);
  return pickRay(scene, data, clip, o, d, options);
}

}  // namespace incise::viewer
