#pragma once
// The optical model of paper section 5, written once: the CPU reference calls these
// functions in double precision and shaders/optical_model.glsl mirrors them line by
// line (a test renders both and compares).
//
// Emission-absorption with a source term g = E + S (5.1): the transfer function gives
// the emission colour c and extinction tau; lighting turns c into a shaded colour
// (Blinn-Phong, the normalized data gradient as normal). Opacity and source are adapted
// to the step length: alpha = 1 - exp(-tau ds), contribution c_shaded * alpha.
//
// Clip surfaces in lit volumes:
// - skin (5.2): the first step of an interval that starts on a clip surface is lit with
//   the clip-surface normal. Its weight is one step, so it vanishes as dx -> 0.
// - impregnation (5.2-5.4): within distance d < thickness of the clip surface (on the
//   visible side) the illumination is w(d) S_srf + (1 - w(d)) S_vol, with S_srf lit by
//   the distance-field gradient (the parallel-transported surface normal). Visibility
//   is untouched; w has compact support, so the image converges as dx -> 0.
// - surface (5.5): the clip surface is a 2D surface with a virtual thickness dx_srf:
//   t_srf = exp(-tau(s_srf) dx_srf), contribution c_shaded(n_mesh) (1 - t_srf),
//   composited in depth order, independent of dx.
#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "render/scene.h"

namespace incise::optics {

// Below this gradient magnitude (per mm, relative to the data range) the direction is
// noise: the lit colour fades continuously to the unlit one, so no NaN and no flicker.
inline double gradientConfidence(double gradientMagnitude, double epsilon) {
  return std::clamp(gradientMagnitude / epsilon, 0.0, 1.0);
}

// Blinn-Phong, two-sided (a cut face is lit from whichever side the viewer sees).
// `n` unit normal (any orientation), `toEye` unit vector from the sample to the eye.
inline glm::dvec3 blinnPhong(const Shading& sh, const glm::dvec3& colour, const glm::dvec3& n, const glm::dvec3& toEye,
                             const glm::dvec3& viewForward, double confidence) {
  glm::dvec3 nn = glm::dot(n, toEye) < 0.0 ? -n : n;
  glm::dvec3 result = sh.ambient * colour;
  for (const Light& light : sh.lights) {
    const glm::dvec3 travel = light.headlight ? viewForward : light.direction;
    const glm::dvec3 toLight = -travel;
    const double diff = std::max(0.0, glm::dot(nn, toLight));
    const glm::dvec3 h = glm::normalize(toLight + toEye);
    const double spec = diff > 0.0 ? std::pow(std::max(0.0, glm::dot(nn, h)), sh.shininess) : 0.0;
    // Unlit fallback (confidence 0): as if the surface faced the light, without highlight.
    const double diffuse = confidence * diff + (1.0 - confidence);
    result += light.colour * (sh.diffuse * diffuse * colour + sh.specular * confidence * spec);
  }
  return result;
}

// Gradient-magnitude modulation of opacity (Levoy): the extinction is scaled by
// clamp(|grad| * scale / window, 0, 1), so homogeneous regions fade and boundaries stay.
inline double gradientOpacityWeight(double gradientMagnitude, double window, double scaleMm) {
  return std::clamp(gradientMagnitude * scaleMm / window, 0.0, 1.0);
}

// Weight of the impregnation layer at distance d >= 0 from the clip surface.
inline double layerWeight(WeightFunction f, double d, double thickness) {
  const double x = d / thickness;
  if (x >= 1.0 || x < 0.0) return 0.0;
  switch (f) {
    case WeightFunction::Step:
      return 1.0;
    case WeightFunction::Linear:
      return 1.0 - x;
    case WeightFunction::Smooth: {
      const double y = 1.0 - x;
      return y * y * (3.0 - 2.0 * y);  // smoothstep from the layer's far side
    }
  }
  return 0.0;
}

// Opacity of a step of length ds: 1 - exp(-tau ds), computed as -expm1 so a very
// transparent transfer function (tau ds ~ 1e-12) keeps every digit (issue 11).
inline double stepAlpha(double tau, double ds) { return -std::expm1(-tau * ds); }

// Alpha of the surface model's virtual layer.
inline double surfaceAlpha(double tau, double dxSurface) { return stepAlpha(tau, dxSurface); }
// The surface model's layer thickness h = min(dx_srf, len) for a visible interval of length
// `len` (mm) behind the clip surface: the layer is no thicker than the material it stands for.
// So the layer vanishes with the interval instead of jumping from nothing to a full layer
// where a ray grazes the clip object (a sliver that rasterized depth layers may miss while
// the exact ray-mesh hits keep it, or the other way round): stable under the geometry's
// rounding, as the skin model's one step of min(dx, len) is. The mark scales by h / dx_srf.
inline double surfaceLayerThickness(double dxSurface, double len) { return std::min(dxSurface, std::max(len, 0.0)); }

// The surface mark (Fig. 13b, shading.mark_clip_surface): "an additional ambient lighting
// term makes the clipping object visible as a dark-gray surface" - the whole clip surface,
// also where the volume there is transparent. A dark-gray surface of this colour and alpha
// lies under the surface model's lit layer (premultiplied "over": the layer in front of it).
inline constexpr double kMarkGrey = 0.3, kMarkAlpha = 0.5;
// The surface model's layer with the mark: premultiplied colour `c` (alpha * lit colour) and
// `alpha` become the layer over the mark.
// `coverage` (h / dx_srf, surfaceLayerThickness) scales the mark's alpha with the layer's.
inline void addSurfaceMark(glm::dvec3& c, double& alpha, double coverage = 1.0) {
  const double markAlpha = kMarkAlpha * coverage;
  c += (1.0 - alpha) * markAlpha * glm::dvec3(kMarkGrey);
  alpha += (1.0 - alpha) * markAlpha;
}

}  // namespace incise::optics
