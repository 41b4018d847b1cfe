// Clipping in moving frames (issue 13, session 7): the depth layers' lean draw
// (DepthLayers::setLeanDraw, on by default: the draw only appends fragments, the rectangle comes
// from the meshes' projected vertices, the longest list and the cap-hit pixels from the resolve,
// one read-back) against session 6's draw with per-row statistics and against the peel, bit for
// bit, through one DepthLayers rebuilt as in a drag (camera steps, the mesh leaving the image and
// coming back, crossing its border, the eye inside it, the cap hit, the lists growing mid-drag);
// then whole ray-depth and multipass frames of a drag through one renderer, pixel for pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "render/clip/clip_resources.h"
#include "render/common/depth_layers.h"
#include "render/common/gpu_mesh.h"
#include "render/ray/ray_renderer.h"
#include "render/slice/slice_renderer.h"
#include "segmentation/clip_shapes.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

// Restores the process-wide switches whatever a test does.
struct Switches {
  Switches(bool singlePass, bool lean) : single(DepthLayers::singlePass()), leanBefore(DepthLayers::leanDraw()) {
    DepthLayers::setSinglePass(singlePass);
    DepthLayers::setLeanDraw(lean);
  }
  ~Switches() {
    DepthLayers::setSinglePass(single);
    DepthLayers::setLeanDraw(leanBefore);
  }
  bool single, leanBefore;
};

enum class Build { Peel, Session6, Lean };
const char* buildName(Build b) { return b == Build::Peel ? "peel" : b == Build::Session6 ? "session-6 draw" : "lean"; }

struct Layers {
  int count = 0;
  long capHit = 0, maxFragments = -1;
  int draws = 0;
  bool single = false;
  std::vector<std::vector<glm::vec2>> layers;
  std::vector<std::vector<glm::vec4>> normals;
};

Layers capture(const DepthLayers& d, int capacity, bool normals) {
  Layers b;
  b.count = d.layerCount();
  b.capHit = d.capHitPixels();
  b.maxFragments = d.maxFragmentsPerPixel();
  b.draws = d.fragmentDraws();
  b.single = d.lastBuildSinglePass();
  for (int i = 0; i < capacity; ++i) {
    b.layers.push_back(d.readLayer(i));
    if (normals) b.normals.push_back(d.readNormals(i));
  }
  return b;
}

// Bit for bit: every layer's words everywhere, the normals wherever the reference has a fragment.
// Returns the layer fragments compared.
long expectSame(const Layers& want, const Layers& got, const std::string& what) {
  EXPECT_EQ(got.count, want.count) << what;
  EXPECT_EQ(got.capHit, want.capHit) << what;
  EXPECT_EQ(got.layers.size(), want.layers.size()) << what;
  long fragments = 0;
  for (size_t i = 0; i < want.layers.size() && i < got.layers.size(); ++i) {
    long differing = 0, normalsDiffering = 0;
    for (size_t p = 0; p < want.layers[i].size(); ++p) {
      if (std::memcmp(&want.layers[i][p], &got.layers[i][p], sizeof(glm::vec2)) != 0) ++differing;
      if (want.layers[i][p].y == 0.0f) continue;
      ++fragments;
      if (!want.normals.empty() && std::memcmp(&want.normals[i][p], &got.normals[i][p], sizeof(glm::vec4)) != 0)
        ++normalsDiffering;
    }
    EXPECT_EQ(differing, 0) << what << ": layer " << i << " differs at " << differing << " pixels";
    EXPECT_EQ(normalsDiffering, 0) << what << ": layer " << i << " normals differ at " << normalsDiffering << " pixels";
  }
  return fragments;
}

Camera lookingAt(double azimuth, double elevation, double diagonal = 60.0) {
  return Camera::framing(glm::dvec3(0.0), diagonal, azimuth, elevation);
}

// One step of a drag: the camera, the mesh's pose, the layer cap, normals.
struct Step {
  std::string name;
  Camera camera;
  glm::dmat4 pose{1.0};
  int maxLayers = 16;
  bool normals = false;
};

// A drag through one DepthLayers per build kind (kept across the steps, as the renderers keep
// theirs), each step compared with a fresh peel.
void expectDragMatchesTheFreshPeel(const std::vector<TriangleMesh>& meshes, const std::vector<Step>& steps, int width,
                                   int height, const std::string& name) {
  std::vector<std::unique_ptr<GpuMesh>> gpu;
  for (const auto& m : meshes) gpu.push_back(std::make_unique<GpuMesh>(m));
  DepthLayers lean, session6;
  long fragments = 0;
  int grew = 0, capHit = 0, empty = 0;
  for (const Step& st : steps) {
    std::vector<ClipMeshInstance> inst;
    for (const auto& g : gpu) inst.push_back({g.get(), st.pose});
    const std::string what = name + ", " + st.name + (st.normals ? ", normals" : "");
    Layers fresh;
    {
      Switches sw(false, true);
      DepthLayers peel;
      peel.build(inst, st.camera, width, height, st.maxLayers, st.normals);
      fresh = capture(peel, st.maxLayers, st.normals);
    }
    for (Build b : {Build::Session6, Build::Lean}) {
      Switches sw(true, b == Build::Lean);
      DepthLayers& d = b == Build::Lean ? lean : session6;
      d.build(inst, st.camera, width, height, st.maxLayers, st.normals);
      const Layers got = capture(d, st.maxLayers, st.normals);
      EXPECT_TRUE(got.single) << what << ", " << buildName(b) << ": fell back to peeling";
      const long f = expectSame(fresh, got, what + ", " + buildName(b) + " against a fresh peel");
      if (b == Build::Lean) {
        fragments += f;
        grew += got.draws > 1 ? 1 : 0;
        capHit += got.capHit > 0 ? 1 : 0;
        empty += f == 0 ? 1 : 0;
      }
    }
  }
  std::printf(
      "[ measure  ] %s: %zu steps, %ld layer fragments, %d steps with the lists grown, %d with the cap hit, "
      "%d with no fragment\n",
      name.c_str(), steps.size(), fragments, grew, capHit, empty);
  EXPECT_GT(fragments, 0) << name;
}

TEST(GlClipMoving, LeanDrawLayersAreThePeelsThroughADrag) {
  auto ctx = test::makeTestContext();
  const TriangleMesh torus = ClipShape::torus(glm::dvec3(0.0), 15.0, 6.0).mesh(48);
  std::vector<Step> steps;
  // A drag: small camera steps (as bench_table1 --moving), then bigger ones.
  for (int i = 0; i < 6; ++i) steps.push_back({"azimuth step " + std::to_string(i), lookingAt(10.0 + 1e-4 * i, 20.0)});
  for (int i = 0; i < 4; ++i)
    steps.push_back({"orbit " + std::to_string(i), lookingAt(10.0 + 25.0 * i, 20.0 - 9.0 * i)});
  // The torus moved across the image border, off the image, and back.
  Step across{"across the border", lookingAt(0.0, 10.0)};
  across.pose[3] = glm::dvec4(24.0, 6.0, 0.0, 1.0);
  steps.push_back(across);
  Step off{"off the image", lookingAt(0.0, 10.0)};
  off.pose[3] = glm::dvec4(400.0, 0.0, 0.0, 1.0);
  steps.push_back(off);
  steps.push_back({"back in", lookingAt(5.0, 10.0)});
  // Normals on and off mid-drag, the cap lowered (hit) and raised again.
  Step lit{"lit", lookingAt(6.0, 11.0)};
  lit.normals = true;
  steps.push_back(lit);
  Step capped{"cap 2", lookingAt(0.0, 0.0)};
  capped.maxLayers = 2;
  steps.push_back(capped);
  Step cappedLit = capped;
  cappedLit.name = "cap 2, lit";
  cappedLit.normals = true;
  steps.push_back(cappedLit);
  steps.push_back({"cap 16 again", lookingAt(1.0, 0.0)});
  // The eye inside the torus's tube: the mesh around the eye (no bound on its projection).
  Step inside{"eye inside", lookingAt(0.0, 0.0)};
  const Camera::Frame f = inside.camera.frame();
  inside.pose[3] = glm::dvec4(f.eye - 15.0 * f.right, 1.0);
  steps.push_back(inside);
  Step ortho{"orthographic", lookingAt(20.0, 60.0)};
  ortho.camera.projection = Projection::Orthographic;
  ortho.camera.orthoHeight = 50.0;
  steps.push_back(ortho);
  expectDragMatchesTheFreshPeel({torus}, steps, 64, 48, "torus drag");
}

TEST(GlClipMoving, LeanDrawGrowsItsListsMidDragAsTheSession6DrawDoes) {
  auto ctx = test::makeTestContext();
  // Cubes in a row along the view of the second step (orthographic): 2 fragments per cube through
  // their middle, 24 there, past the 8 slots the lists start with (they grow mid-drag) and past a
  // cap of 10 (the cap-hit pixels); seen from the side first (2 fragments per pixel).
  Camera along = lookingAt(0.0, 0.0);
  along.projection = Projection::Orthographic;
  along.orthoHeight = 24.0;
  Camera side = along;
  side.azimuthDeg += 90.0;
  side.orthoHeight = 90.0;
  TriangleMesh row;
  for (int i = 0; i < 12; ++i) {
    const TriangleMesh cube = ClipShape::box((i - 5.5) * 6.0 * along.frame().forward, glm::dvec3(1.5)).mesh(4);
    const uint32_t base = uint32_t(row.vertices.size());
    row.vertices.insert(row.vertices.end(), cube.vertices.begin(), cube.vertices.end());
    for (auto t : cube.triangles) row.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  const std::vector<TriangleMesh> cubes = {row};
  std::vector<Step> steps;
  steps.push_back({"from the side", side});
  steps.push_back({"along the row", along});
  Step alongLit{"along the row, lit", along};
  alongLit.normals = true;
  steps.push_back(alongLit);
  Step capped{"along the row, cap 10", along};
  capped.maxLayers = 10;
  steps.push_back(capped);
  steps.push_back({"from the side again", side});
  expectDragMatchesTheFreshPeel(cubes, steps, 48, 48, "cubes");
}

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
  s.shading.enabled = true;
  Light head;
  s.shading.lights = {head};
  s.shading.clipSurface = model;
  s.shading.weight = WeightFunction::Linear;
  s.shading.layerThicknessMm = 3.0;
}

// Frames of a drag (the layers rebuilt every frame) through one renderer per build kind: the
// lean draw's frames against session 6's and the peel's, word for word.
TEST(GlClipMoving, RayDepthAndMultipassDragFramesAreThoseOfTheSession6DrawAndThePeel) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("fig9", 48);
  for (int variant = 0; variant < 4; ++variant) {
    const bool multipass = variant == 3;
    Scene s = torusScene(data, multipass ? ClipTechnique::Multipass : ClipTechnique::RayDepth);
    std::string name = multipass ? "multipass, impregnation" : "ray-depth, unlit";
    if (variant == 1) {
      lit(s, ClipSurfaceModel::Impregnation);
      name = "ray-depth, impregnation";
    } else if (variant == 2) {
      lit(s, ClipSurfaceModel::Surface);
      s.clip.mode = ClipMode::Probe;
      name = "ray-depth, surface model, probe";
    } else if (multipass) {
      lit(s, ClipSurfaceModel::Impregnation);
    }
    const ClipResources res = resolveClipResources(s, data);
    const GlClipGeometry geo = multipass ? proceduralClipGeometry(s, data, 64) : GlClipGeometry{};
    RayRenderer ray[3];
    SliceRenderer slice[3];
    const double azimuth = s.camera.azimuthDeg;
    int frames = 0;
    for (int f = 0; f < 4; ++f) {
      s.camera.azimuthDeg = azimuth + (f < 2 ? 1e-4 * f : 7.0 * f);
      ImageRGBA img[3];
      RenderReport rep[3];
      for (int b = 0; b < 3; ++b) {
        Switches sw(b != 0, b == 2);  // 0 the peel, 1 session 6's draw, 2 the lean draw
        img[b] = multipass ? slice[b].render(s, data, geo, &rep[b]) : ray[b].render(s, data, res, &rep[b]);
      }
      for (int b = 0; b < 2; ++b) {
        const std::string what = name + ", frame " + std::to_string(f) + ": lean against " +
                                 buildName(b == 0 ? Build::Peel : Build::Session6);
        EXPECT_GT(rep[b].peelLayers, 2) << what;
        EXPECT_EQ(rep[2].peelLayers, rep[b].peelLayers) << what;
        EXPECT_EQ(rep[2].capHitPixels, rep[b].capHitPixels) << what;
        ASSERT_EQ(img[2].rgba.size(), img[b].rgba.size()) << what;
        EXPECT_EQ(std::memcmp(img[2].rgba.data(), img[b].rgba.data(), img[b].rgba.size() * sizeof(float)), 0)
            << what << ": the frame differs (max RGB difference " << test::maxRgbDifference(img[2], img[b]) << ")";
      }
      ++frames;
    }
    std::printf("[ measure  ] %s: %d drag frames, the same words with the lean draw, session 6's and the peel\n",
                name.c_str(), frames);
  }
}

}  // namespace
}  // namespace incise
