// Paper section 5's fourth requirement, on the CPU reference: images converge as
// dx -> 0 for the impregnation and surface models, while the skin's contribution vanishes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "render/optical_model.h"
#include "render/reference/reference_renderer.h"
#include "segmentation/phantoms.h"

namespace incise {
namespace {

double maxDiff(const ImageRGBA& a, const ImageRGBA& b) {
  double m = 0.0;
  for (size_t i = 0; i < a.rgba.size(); ++i) m = std::max(m, double(std::abs(a.rgba[i] - b.rgba[i])));
  return m;
}

// A lit block whose value rises along x (so the data gradient points along x), cut by a
// sphere whose surface normal differs from it everywhere but one point.
struct LitScene {
  VolumeData data;
  Scene scene;
  LitScene(ClipSurfaceModel model, WeightFunction weight = WeightFunction::Linear) {
    Grid g;
    g.dims = glm::ivec3(24);
    g.spacing = glm::dvec3(2.0);
    g.origin = -g.toWorld(glm::dvec3(11.5));
    std::vector<float> v(g.voxelCount());
    for (int k = 0; k < 24; ++k)
      for (int j = 0; j < 24; ++j)
        for (int i = 0; i < 24; ++i) v[g.linearIndex(i, j, k)] = 0.3f + 0.4f * float(i) / 23.0f;
    data = VolumeData::fromVolume(Volume::fromFloats(g, v));
    scene.tf.window = 1.0;
    scene.tf.level = 0.5;
    scene.tf.points = {{0.0, {0.9, 0.6, 0.3}, 0.15}, {1.0, {0.3, 0.6, 0.9}, 0.15}};
    scene.render.width = scene.render.height = 20;
    scene.camera = Camera::framing(g.centre(), g.diagonal(), 30, 20);
    scene.clip.technique = ClipTechnique::Analytic;
    scene.clip.mode = ClipMode::Cut;
    ClipObject s;
    s.shape = ClipShape::sphere(glm::dvec3(-10, -10, 8), 16.0);
    scene.clip.objects = {s};
    scene.shading.enabled = true;
    scene.shading.lights = {Light{}};
    scene.shading.clipSurface = model;
    scene.shading.weight = weight;
    scene.shading.layerThicknessMm = 3.0;
  }
  ImageRGBA render(double dx) const { return ReferenceRenderer({dx, 0.0, 0}).render(scene, data); }
};

TEST(OpticalModel, WeightFunctionsHaveCompactSupport) {
  for (auto f : {WeightFunction::Step, WeightFunction::Linear, WeightFunction::Smooth}) {
    EXPECT_DOUBLE_EQ(optics::layerWeight(f, 0.0, 2.0), 1.0);
    EXPECT_DOUBLE_EQ(optics::layerWeight(f, 2.0, 2.0), 0.0);
    EXPECT_DOUBLE_EQ(optics::layerWeight(f, 5.0, 2.0), 0.0);
  }
  EXPECT_DOUBLE_EQ(optics::layerWeight(WeightFunction::Linear, 0.5, 2.0), 0.75);
  EXPECT_DOUBLE_EQ(optics::layerWeight(WeightFunction::Smooth, 1.0, 2.0), 0.5);
}

TEST(OpticalModel, ZeroGradientGivesNoNaN) {
  Shading sh;
  sh.lights = {Light{}};
  const glm::dvec3 c = optics::blinnPhong(sh, glm::dvec3(0.5), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0),
                                          glm::dvec3(0, 1, 0), optics::gradientConfidence(0.0, 1e-3));
  EXPECT_TRUE(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b));
  // Confidence 0 gives the unlit (ambient + diffuse) colour, whatever the normal.
  const glm::dvec3 c2 =
      optics::blinnPhong(sh, glm::dvec3(0.5), glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 1, 0), 0.0);
  EXPECT_NEAR(glm::length(c - c2), 0.0, 1e-15);
}

TEST(OpticalModel, ImpregnationAndSurfaceConvergeAsDxShrinks) {
  for (auto model : {ClipSurfaceModel::Impregnation, ClipSurfaceModel::Surface}) {
    const LitScene s(model);
    const double dx = 2.0;
    const ImageRGBA i1 = s.render(dx), i2 = s.render(dx / 2), i4 = s.render(dx / 4), i8 = s.render(dx / 8);
    const double d1 = maxDiff(i1, i2), d2 = maxDiff(i2, i4), d3 = maxDiff(i4, i8);
    SCOPED_TRACE(model == ClipSurfaceModel::Surface ? "surface" : "impregnation");
    std::printf("differences %g %g %g\n", d1, d2, d3);
    // Geometric shrinking, to below a stated tolerance.
    EXPECT_LT(d2, 0.75 * d1);
    EXPECT_LT(d3, 0.75 * d2);
    EXPECT_LT(d3, 0.01);
  }
}

TEST(OpticalModel, SkinContributionVanishesAsDxShrinks) {
  // The skin image minus the unlit-surface image: the cut surface's own contribution.
  const LitScene skin(ClipSurfaceModel::Skin), none(ClipSurfaceModel::None);
  double prev = 1e9;
  for (double dx : {2.0, 1.0, 0.5, 0.25}) {
    const double contribution = maxDiff(skin.render(dx), none.render(dx));
    std::printf("skin contribution at dx %g: %g\n", dx, contribution);
    EXPECT_LT(contribution, 0.7 * prev) << "dx " << dx;
    prev = contribution;
  }
  EXPECT_LT(prev, 0.02);
  // ... while the surface model keeps a finite contribution independent of dx.
  const LitScene surface(ClipSurfaceModel::Surface);
  EXPECT_GT(maxDiff(surface.render(0.25), none.render(0.25)), 0.05);
}

TEST(OpticalModel, ImpregnationChangesOnlyIllumination) {
  // With lighting that equals the unlit colour (ambient 1, no diffuse/specular) the
  // impregnation layer cannot change the image: visibility is untouched.
  LitScene a(ClipSurfaceModel::Impregnation), b(ClipSurfaceModel::None);
  for (Scene* s : {&a.scene, &b.scene}) {
    s->shading.ambient = 1.0;
    s->shading.diffuse = 0.0;
    s->shading.specular = 0.0;
  }
  EXPECT_LT(maxDiff(a.render(0.5), b.render(0.5)), 1e-6);
}

}  // namespace
}  // namespace incise
