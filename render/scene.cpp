#include "render/scene.h"

namespace incise {

Scene defaultScene() {
  Scene s;
  s.volume.phantom = "fig9";
  s.tf = TransferFunction::preset("fig9");
  s.tfSet = true;
  s.render.width = 512;
  s.render.height = 512;
  s.render.stepMm = 0.5;
  s.render.background = glm::dvec3(0.08, 0.08, 0.1);
  // Camera: a three-quarter view from above, framing the 128 mm cube.
  s.camera = Camera::framing(glm::dvec3(0.0), 128.0 * 1.7320508, 35.0, 25.0);
  s.cameraSet = true;
  s.clip.technique = ClipTechnique::Analytic;
  s.clip.mode = ClipMode::Cut;
  ClipObject sphere;
  sphere.shape = ClipShape::sphere(glm::dvec3(40.0, -40.0, 40.0), 55.0);
  s.clip.objects.push_back(sphere);
  return s;
}

}  // namespace incise
