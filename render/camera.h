#pragma once
// The orbit camera both renderers share. Conventions (docs/conventions.md):
// - azimuth 0, elevation 0 looks from anterior (-y, LPS) toward posterior, superior (+z) up;
//   azimuth turns about the superior axis toward the patient's left, elevation lifts the eye
//   toward superior; roll turns the image about the view direction.
// - Pixel (x, y), y = 0 the top row, is sampled at its centre.
// - A ray is origin + t * dir with |dir| = 1 and t in mm.
#include <vector>

#include <glm/glm.hpp>

namespace incise {

enum class Projection { Perspective, Orthographic };

// The camera fields Camera::fit leaves as they are.
struct CameraFitKeep {
  bool target = false, distance = false, orthoHeight = false, nearFar = false;
};

struct Camera {
  glm::dvec3 target{0.0};
  double distance = 400.0;  // mm from target to eye
  double azimuthDeg = 0.0;
  double elevationDeg = 0.0;
  double rollDeg = 0.0;
  Projection projection = Projection::Perspective;
  double fovYDeg = 30.0;       // perspective
  double orthoHeight = 200.0;  // orthographic: mm covered by the image height
  double nearMm = 1.0, farMm = 4000.0;

  struct Frame {
    glm::dvec3 eye, forward, right, up;  // orthonormal, right-handed view basis
  };
  Frame frame() const;
  // Ray through the centre of pixel (x, y) of a width x height image.
  void ray(double px, double py, int width, int height, glm::dvec3& origin, glm::dvec3& dir) const;
  // GL-style matrices (right-handed view, depth in [0,1] after the viewport transform).
  glm::dmat4 view() const;
  glm::dmat4 projectionMatrix(double aspect) const;
  // Ray parameter of the near plane along `dir` (rays start there).
  double nearT(const glm::dvec3& dir) const;
  // Window depth [0,1] of a point at eye-space distance along forward `zEye` (> 0), and back.
  double windowDepth(double zEye) const;
  double eyeDepth(double windowDepth) const;

  // A camera framing a box of diagonal `diagonalMm` around `centre` (its bounding sphere).
  static Camera framing(const glm::dvec3& centre, double diagonalMm, double azimuth = 0.0, double elevation = 0.0);

  // Frames `points` (a box's corners, say) for an image of `aspect` = width / height:
  // keeps the angles, roll, projection and field of view and sets what `keep` does not
  // name, so the points' projection fills `fill` of the image on its binding side and is
  // centred (perspective: the exact tightest eye position; orthographic: the height).
  // Near and far bracket the points.
  using Keep = CameraFitKeep;
  void fit(const std::vector<glm::dvec3>& points, double aspect, double fill = 0.9, Keep keep = {});
};

}  // namespace incise
