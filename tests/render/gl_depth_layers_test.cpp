// Depth layers in one draw (issue 13, session 6): DepthLayers::build with one draw of the
// meshes and a resolve against the same build by peeling (DepthLayers::setSinglePass(false)),
// bit for bit: every layer (depth, signed object code), the normals wherever a layer holds a
// fragment, layerCount() and capHitPixels(); then whole frames of ray-depth clipping and of
// the slice renderer's multipass, which read those layers, pixel for pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "render/clip/clip_resources.h"
#include "render/common/depth_layers.h"
#include "render/common/gpu_mesh.h"
#include "render/gl/gl_functions.h"
#include "render/ray/ray_renderer.h"
#include "render/slice/slice_renderer.h"
#include "segmentation/clip_shapes.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

// Restores the process-wide switch whatever a test does.
struct SinglePass {
  explicit SinglePass(bool on) : before(DepthLayers::singlePass()) { DepthLayers::setSinglePass(on); }
  ~SinglePass() { DepthLayers::setSinglePass(before); }
  bool before;
};

struct Built {
  int count = 0;
  long capHit = 0;
  bool single = false;
  long maxFragments = -1;
  std::vector<std::vector<glm::vec2>> layers;
  std::vector<std::vector<glm::vec4>> normals;
};

Built capture(const DepthLayers& d, int capacity, bool normals) {
  Built b;
  b.count = d.layerCount();
  b.capHit = d.capHitPixels();
  b.single = d.lastBuildSinglePass();
  b.maxFragments = d.maxFragmentsPerPixel();
  for (int i = 0; i < capacity; ++i) {
    b.layers.push_back(d.readLayer(i));
    if (normals) b.normals.push_back(d.readNormals(i));
  }
  return b;
}

struct Case {
  std::string name;
  std::vector<TriangleMesh> meshes;
  std::vector<glm::dmat4> poses;
  Camera camera;
  int width = 64, height = 48, maxLayers = 16;
};

// Bit for bit: the float words, so -0 against +0 or two NaN payloads would fail too.
void expectSameLayers(const Built& peel, const Built& single, const std::string& name) {
  EXPECT_FALSE(peel.single) << name;
  EXPECT_TRUE(single.single) << name << ": the single-pass build fell back to peeling";
  EXPECT_EQ(single.count, peel.count) << name;
  EXPECT_EQ(single.capHit, peel.capHit) << name;
  ASSERT_EQ(single.layers.size(), peel.layers.size());
  long fragments = 0, normalsCompared = 0;
  for (size_t i = 0; i < peel.layers.size(); ++i) {
    const auto& a = peel.layers[i];
    const auto& b = single.layers[i];
    ASSERT_EQ(a.size(), b.size());
    long differing = 0;
    for (size_t p = 0; p < a.size(); ++p) {
      if (std::memcmp(&a[p], &b[p], sizeof(glm::vec2)) != 0) ++differing;
      if (a[p].y == 0.0f) continue;
      ++fragments;
      if (peel.normals.empty()) continue;
      ++normalsCompared;
      EXPECT_EQ(std::memcmp(&peel.normals[i][p], &single.normals[i][p], sizeof(glm::vec4)), 0)
          << name << ": layer " << i << " pixel " << p << " normal (" << peel.normals[i][p].x << ", "
          << peel.normals[i][p].y << ", " << peel.normals[i][p].z << ") vs (" << single.normals[i][p].x << ", "
          << single.normals[i][p].y << ", " << single.normals[i][p].z << ")";
    }
    EXPECT_EQ(differing, 0) << name << ": layer " << i << " differs at " << differing << " pixels";
  }
  std::printf(
      "[ measure  ] %s: %d layers, %ld layer fragments, %ld normals compared, %ld cap-hit pixels, largest "
      "list %ld\n",
      name.c_str(), peel.count, fragments, normalsCompared, peel.capHit, single.maxFragments);
  EXPECT_GT(fragments, 0) << name << ": the case has no fragment";
}

// Builds `c` by peeling and in one draw, each in a fresh DepthLayers, with and without normals.
void expectSinglePassEqualsThePeel(const Case& c) {
  std::vector<std::unique_ptr<GpuMesh>> gpu;
  std::vector<ClipMeshInstance> inst;
  for (size_t i = 0; i < c.meshes.size(); ++i) {
    gpu.push_back(std::make_unique<GpuMesh>(c.meshes[i]));
    inst.push_back({gpu.back().get(), c.poses[i]});
  }
  for (bool normals : {false, true}) {
    Built peel, single;
    {
      SinglePass off(false);
      DepthLayers d;
      d.build(inst, c.camera, c.width, c.height, c.maxLayers, normals);
      peel = capture(d, c.maxLayers, normals);
    }
    {
      SinglePass on(true);
      DepthLayers d;
      d.build(inst, c.camera, c.width, c.height, c.maxLayers, normals);
      single = capture(d, c.maxLayers, normals);
    }
    expectSameLayers(peel, single, c.name + (normals ? ", normals" : ""));
  }
}

const glm::dvec3 kCentre(0.0);

Camera lookingAt(double azimuth, double elevation, double diagonal = 60.0) {
  Camera cam = Camera::framing(kCentre, diagonal, azimuth, elevation);
  return cam;
}

Case oneMesh(const std::string& name, const TriangleMesh& m, const Camera& cam) {
  Case c;
  c.name = name;
  c.meshes = {m};
  c.poses = {glm::dmat4(1.0)};
  c.camera = cam;
  return c;
}

TEST(GlDepthLayers, SinglePassEqualsThePeelOnATorusEdgeOn) {
  auto ctx = test::makeTestContext();
  const TriangleMesh torus = ClipShape::torus(kCentre, 15.0, 6.0).mesh(48);
  Case c = oneMesh("torus edge-on", torus, lookingAt(0.0, 0.0));
  expectSinglePassEqualsThePeel(c);
  c.name = "torus from above, orthographic";
  c.camera = lookingAt(20.0, 60.0);
  c.camera.projection = Projection::Orthographic;
  c.camera.orthoHeight = 50.0;
  expectSinglePassEqualsThePeel(c);
}

TEST(GlDepthLayers, SinglePassEqualsThePeelOnNestedSpheres) {
  auto ctx = test::makeTestContext();
  // Two components of one mesh, one inside the other: four layers through the middle.
  const TriangleMesh outer = ClipShape::sphere(kCentre, 20.0).mesh(40);
  const TriangleMesh inner = ClipShape::sphere(kCentre + glm::dvec3(2.0, 0.0, 1.0), 8.0).mesh(24);
  TriangleMesh both = outer;
  const uint32_t base = uint32_t(both.vertices.size());
  both.vertices.insert(both.vertices.end(), inner.vertices.begin(), inner.vertices.end());
  for (auto t : inner.triangles) both.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  expectSinglePassEqualsThePeel(oneMesh("nested spheres", both, lookingAt(30.0, 20.0)));
}

TEST(GlDepthLayers, SinglePassEqualsThePeelOnCoincidentFacesOfTwoObjects) {
  auto ctx = test::makeTestContext();
  // The same sphere twice, and a box sharing a face plane with another: fragments at equal
  // depth, ordered by triangle number in both builds.
  Case c;
  c.name = "coincident objects";
  const TriangleMesh s = ClipShape::sphere(kCentre, 14.0).mesh(32);
  c.meshes = {s, s, ClipShape::box(kCentre + glm::dvec3(0, 0, 10), glm::dvec3(8.0)).mesh(4),
              ClipShape::box(kCentre + glm::dvec3(0, 0, 26), glm::dvec3(8.0)).mesh(4)};
  c.poses = std::vector<glm::dmat4>(4, glm::dmat4(1.0));
  c.camera = lookingAt(10.0, 5.0);
  expectSinglePassEqualsThePeel(c);
}

TEST(GlDepthLayers, SinglePassEqualsThePeelWithTheCameraInsideAndAcrossTheNearPlane) {
  auto ctx = test::makeTestContext();
  const Camera cam = lookingAt(25.0, 15.0);
  const glm::dvec3 eye = cam.frame().eye;
  // Around the eye: its back faces only, a front face clamped to depth 0 where it crosses the near plane.
  expectSinglePassEqualsThePeel(oneMesh("camera inside a sphere", ClipShape::sphere(eye, 30.0).mesh(40), cam));
  // From behind the eye to past the centre: crosses the near plane.
  const Camera::Frame f = cam.frame();
  const glm::dmat3 rot(f.right, f.up, -f.forward);
  const double half = 0.5 * glm::length(kCentre - eye) + 5.0;
  expectSinglePassEqualsThePeel(
      oneMesh("box across the near plane",
              ClipShape::box(0.5 * (eye + kCentre) + 6.0 * f.right, glm::dvec3(12.0, 9.0, half), rot).mesh(6), cam));
  // A half-space's large box: faces beyond the far plane clamp to depth 1.
  Case far = oneMesh("half-space past the far plane",
                     ClipShape::halfSpace(kCentre, glm::normalize(glm::dvec3(1, -1, 0.5))).mesh(8, 5000.0), cam);
  expectSinglePassEqualsThePeel(far);
}

TEST(GlDepthLayers, SinglePassEqualsThePeelOnMirroredAndPosedObjects) {
  auto ctx = test::makeTestContext();
  Case c;
  c.name = "mirrored and posed";
  const TriangleMesh torus = ClipShape::torus(kCentre, 10.0, 4.0).mesh(32);
  c.meshes = {torus, torus, ClipShape::box(kCentre, glm::dvec3(6.0, 3.0, 9.0)).mesh(4)};
  c.poses = {glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(-8, 0, 0)), glm::dvec3(-1.0, 1.0, 1.0)),
             glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(8, 2, 0)), 0.7, glm::dvec3(1, 1, 0)),
             glm::rotate(glm::dmat4(1.0), 0.4, glm::dvec3(0, 0, 1))};
  c.camera = lookingAt(-30.0, 30.0);
  expectSinglePassEqualsThePeel(c);
}

// `n` cubes of edge 3 mm, 6 mm apart along `dir` through the centre, as one mesh: 2n layers.
TriangleMesh cubeRow(const glm::dvec3& dir, int n) {
  TriangleMesh all;
  for (int i = 0; i < n; ++i) {
    const TriangleMesh cube = ClipShape::box(kCentre + (i - 0.5 * (n - 1)) * 6.0 * dir, glm::dvec3(1.5)).mesh(4);
    const uint32_t base = uint32_t(all.vertices.size());
    all.vertices.insert(all.vertices.end(), cube.vertices.begin(), cube.vertices.end());
    for (auto t : cube.triangles) all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return all;
}

TEST(GlDepthLayers, SinglePassEqualsThePeelWhenTheCapIsHitAndTheListsGrow) {
  auto ctx = test::makeTestContext();
  Camera cam = lookingAt(0.0, 0.0);
  cam.projection = Projection::Orthographic;
  cam.orthoHeight = 24.0;
  // 12 cubes in a row: 24 fragments through their middle, past 8 slots (the lists grow in the
  // same build) and past a cap of 10 layers (capHitPixels counts the pixels), then under a cap of 32.
  Case c = oneMesh("12 cubes, cap 10", cubeRow(cam.frame().forward, 12), cam);
  c.maxLayers = 10;
  expectSinglePassEqualsThePeel(c);
  c.name = "12 cubes, cap 32";
  c.maxLayers = 32;
  expectSinglePassEqualsThePeel(c);
}

TEST(GlDepthLayers, OneDepthLayersAcrossScenesEqualsAFreshPeelEachTime) {
  // What a drag does: one DepthLayers rebuilt for changing cameras, meshes and caps, with and
  // without normals. The resolve clears only the layers the previous build wrote, so stale
  // fragments of a deeper earlier scene must be gone.
  auto ctx = test::makeTestContext();
  const TriangleMesh torus = ClipShape::torus(kCentre, 15.0, 6.0).mesh(40);
  Camera ortho = lookingAt(0.0, 0.0);
  ortho.projection = Projection::Orthographic;
  ortho.orthoHeight = 24.0;
  const TriangleMesh row = cubeRow(ortho.frame().forward, 6);
  const TriangleMesh sphere = ClipShape::sphere(kCentre, 12.0).mesh(24);
  GpuMesh gTorus(torus), gRow(row), gSphere(sphere);
  struct Step {
    const GpuMesh* mesh;
    Camera cam;
    int maxLayers;
    bool normals;
  };
  const std::vector<Step> steps = {
      {&gTorus, lookingAt(0.0, 0.0), 16, false},   {&gRow, ortho, 16, true},
      {&gSphere, lookingAt(40.0, 10.0), 16, true}, {&gRow, ortho, 8, false},
      {&gTorus, lookingAt(0.0, 1e-4), 16, true},   {&gRow, ortho, 16, false},
      {&gSphere, lookingAt(50.0, 10.0), 6, false},
  };
  DepthLayers reused;
  SinglePass on(true);
  for (size_t k = 0; k < steps.size(); ++k) {
    const Step& s = steps[k];
    const std::vector<ClipMeshInstance> inst = {{s.mesh, glm::dmat4(1.0)}};
    reused.build(inst, s.cam, 56, 40, s.maxLayers, s.normals);
    const Built single = capture(reused, 16, s.normals);
    Built peel;
    {
      DepthLayers::setSinglePass(false);
      DepthLayers fresh;
      fresh.build(inst, s.cam, 56, 40, 16, s.normals);  // capacity 16 as the reused one's
      fresh.build(inst, s.cam, 56, 40, s.maxLayers, s.normals);
      peel = capture(fresh, 16, s.normals);
      DepthLayers::setSinglePass(true);
    }
    expectSameLayers(peel, single, "step " + std::to_string(k));
  }
}

TEST(GlDepthLayers, SinglePassBuildsWithOneDrawOnceTheListsFit) {
  auto ctx = test::makeTestContext();
  const TriangleMesh torus = ClipShape::torus(kCentre, 15.0, 6.0).mesh(40);
  GpuMesh g(torus);
  const std::vector<ClipMeshInstance> inst = {{&g, glm::dmat4(1.0)}};
  SinglePass on(true);
  DepthLayers d;
  d.build(inst, lookingAt(0.0, 0.0), 64, 48, 16);
  EXPECT_TRUE(d.lastBuildSinglePass());
  EXPECT_EQ(d.fragmentDraws(), 1) << "4 fragments per pixel fit the first 8 slots";
  EXPECT_EQ(d.layerCount(), 4);
  EXPECT_EQ(d.maxFragmentsPerPixel(), 4);
  EXPECT_EQ(d.speculativeLayers(), 0);
  Camera ortho = lookingAt(0.0, 0.0);
  ortho.projection = Projection::Orthographic;
  ortho.orthoHeight = 24.0;
  const TriangleMesh row = cubeRow(ortho.frame().forward, 6);
  GpuMesh gr(row);
  const std::vector<ClipMeshInstance> deep = {{&gr, glm::dmat4(1.0)}};
  d.build(deep, ortho, 64, 48, 16);
  EXPECT_EQ(d.fragmentDraws(), 2) << "12 fragments: the lists grow, the meshes are drawn again";
  EXPECT_EQ(d.layerCount(), 12);
  d.build(deep, ortho, 64, 48, 16);
  EXPECT_EQ(d.fragmentDraws(), 1) << "the grown lists are kept";
}

TEST(GlDepthLayers, TheCallersScissorNeitherCutsTheLayersNorIsLost) {
  auto ctx = test::makeTestContext();
  const TriangleMesh torus = ClipShape::torus(kCentre, 15.0, 6.0).mesh(40);
  GpuMesh g(torus);
  const std::vector<ClipMeshInstance> inst = {{&g, glm::dmat4(1.0)}};
  const Camera cam = lookingAt(0.0, 0.0);
  Built peel;
  {
    SinglePass off(false);
    DepthLayers d;
    d.build(inst, cam, 64, 48, 16, true);
    peel = capture(d, 16, true);
  }
  const auto& api = gl::fn();
  for (bool single : {false, true}) {
    SinglePass mode(single);
    api.glEnable(GL_SCISSOR_TEST);
    api.glScissor(3, 5, 7, 9);
    DepthLayers d;
    d.build(inst, cam, 64, 48, 16, true);
    EXPECT_EQ(api.glIsEnabled(GL_SCISSOR_TEST), GL_TRUE);
    GLint box[4] = {0, 0, 0, 0};
    api.glGetIntegerv(GL_SCISSOR_BOX, box);
    EXPECT_EQ(box[0], 3);
    EXPECT_EQ(box[1], 5);
    EXPECT_EQ(box[2], 7);
    EXPECT_EQ(box[3], 9);
    api.glDisable(GL_SCISSOR_TEST);
    Built b = capture(d, 16, true);
    b.single = true;  // expectSameLayers: the peel's build is compared too
    expectSameLayers(peel, b, single ? "one draw under a scissor" : "peeled under a scissor");
  }
}

TEST(GlDepthLayers, ListsPastTheLimitPeelInstead) {
  // The lists take width x height x slots x 16 bytes (32 with normals). Under a limit that
  // 8 slots exceed the build peels at once; under one that 8 fit but the 12 a pixel needs do
  // not, it peels after the one draw that found the 12. The layers are the peel's either way.
  auto ctx = test::makeTestContext();
  struct Limit {
    explicit Limit(double bytes) : before(DepthLayers::fragmentListLimit()) {
      DepthLayers::setFragmentListLimit(bytes);
    }
    ~Limit() { DepthLayers::setFragmentListLimit(before); }
    double before;
  };
  Camera ortho = lookingAt(0.0, 0.0);
  ortho.projection = Projection::Orthographic;
  ortho.orthoHeight = 24.0;
  const TriangleMesh row = cubeRow(ortho.frame().forward, 6);
  GpuMesh g(row);
  const std::vector<ClipMeshInstance> inst = {{&g, glm::dmat4(1.0)}};
  const int w = 64, h = 48;
  Built peel;
  {
    SinglePass off(false);
    DepthLayers d;
    d.build(inst, ortho, w, h, 16, true);
    peel = capture(d, 16, true);
  }
  SinglePass on(true);
  for (int slotsThatFit : {7, 10}) {
    Limit limit(double(w) * h * slotsThatFit * 32.0);
    DepthLayers d;
    d.build(inst, ortho, w, h, 16, true);
    EXPECT_FALSE(d.lastBuildSinglePass()) << slotsThatFit << " slots fit";
    EXPECT_EQ(d.fragmentDraws(), slotsThatFit < 8 ? 0 : 1) << slotsThatFit << " slots fit";
    Built fallback = capture(d, 16, true);
    fallback.single = true;  // expectSameLayers checks the one-draw build; this one peeled on purpose
    expectSameLayers(peel, fallback, "peeled past a limit of " + std::to_string(slotsThatFit) + " slots");
    // Under the default limit the same DepthLayers draws once more.
    Limit generous(512.0 * 1024 * 1024);
    d.build(inst, ortho, w, h, 16, true);
    EXPECT_TRUE(d.lastBuildSinglePass());
    expectSameLayers(peel, capture(d, 16, true), "one draw after a peel");
  }
}

// Whole frames: ray-depth clipping (unlit, volume shading, impregnation, the surface model)
// and the slice renderer's multipass, with the layers built both ways, pixel for pixel.
Scene torusScene(const VolumeData& data, ClipTechnique t) {
  Scene s = test::phantomScene(data, "fig9", Projection::Perspective, 0.5, 64);
  s.clip.technique = t;
  s.clip.mode = ClipMode::Cut;
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  ClipObject o;
  o.shape = ClipShape::torus(data.grid.centre(), 0.6 * r, 0.25 * r);
  s.clip.objects = {o};
  ClipObject b;
  b.shape = ClipShape::sphere(data.grid.centre() + glm::dvec3(0.3, -0.3, 0.3) * r, 0.35 * r);
  s.clip.objects.push_back(b);
  return s;
}

void lit(Scene& s, ClipSurfaceModel model) {
  s.shading.enabled = model != ClipSurfaceModel::None || s.shading.enabled;
  Light head;
  s.shading.lights = {head};
  s.shading.clipSurface = model;
  s.shading.weight = WeightFunction::Linear;
  s.shading.layerThicknessMm = 3.0;
}

TEST(GlDepthLayers, RayDepthFramesAreTheSameWithTheLayersInOneDraw) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  for (int variant = 0; variant < 4; ++variant) {
    Scene s = torusScene(data, ClipTechnique::RayDepth);
    std::string name = "unlit";
    if (variant == 1) {
      s.shading.enabled = true;
      lit(s, ClipSurfaceModel::None);
      name = "volume shading";
    } else if (variant == 2) {
      lit(s, ClipSurfaceModel::Impregnation);
      name = "impregnation";
    } else if (variant == 3) {
      lit(s, ClipSurfaceModel::Surface);
      name = "surface model";
    }
    for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
      s.clip.mode = mode;
      const ClipResources res = resolveClipResources(s, data);
      ImageRGBA img[2];
      RenderReport rep[2];
      for (int single = 0; single < 2; ++single) {
        SinglePass sp(single == 1);
        RayRenderer r;
        img[single] = r.render(s, data, res, &rep[single]);
      }
      const std::string what = name + (mode == ClipMode::Cut ? ", cut" : ", probe");
      EXPECT_GT(rep[0].peelLayers, 2) << what;
      EXPECT_EQ(rep[1].peelLayers, rep[0].peelLayers) << what;
      EXPECT_EQ(rep[1].capHitPixels, rep[0].capHitPixels) << what;
      ASSERT_EQ(img[1].rgba.size(), img[0].rgba.size());
      EXPECT_EQ(std::memcmp(img[1].rgba.data(), img[0].rgba.data(), img[0].rgba.size() * sizeof(float)), 0)
          << "ray-depth, " << what << ": the frame differs (max RGB difference "
          << test::maxRgbDifference(img[1], img[0]) << ")";
    }
  }
}

TEST(GlDepthLayers, MultipassFramesAreTheSameWithTheLayersInOneDraw) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  for (int variant = 0; variant < 2; ++variant) {
    Scene s = torusScene(data, ClipTechnique::Multipass);
    if (variant == 1) lit(s, ClipSurfaceModel::Impregnation);
    for (ClipMode mode : {ClipMode::Cut, ClipMode::Probe}) {
      s.clip.mode = mode;
      const GlClipGeometry geo = proceduralClipGeometry(s, data, 64);
      ImageRGBA img[2];
      RenderReport rep[2];
      for (int single = 0; single < 2; ++single) {
        SinglePass sp(single == 1);
        SliceRenderer r;
        img[single] = r.render(s, data, geo, &rep[single]);
      }
      const std::string what =
          std::string(variant == 1 ? "impregnation" : "unlit") + (mode == ClipMode::Cut ? ", cut" : ", probe");
      EXPECT_GT(rep[0].peelLayers, 2) << what;
      EXPECT_EQ(rep[1].peelLayers, rep[0].peelLayers) << what;
      ASSERT_EQ(img[1].rgba.size(), img[0].rgba.size());
      EXPECT_EQ(std::memcmp(img[1].rgba.data(), img[0].rgba.data(), img[0].rgba.size() * sizeof(float)), 0)
          << "multipass, " << what << ": the frame differs";
    }
  }
}

}  // namespace
}  // namespace incise
