// Lit frames of the GL ray caster, session 7 (issue 13; docs/performance.md, "Lit frames
// (session 7)"), two levers in ray/raycast.frag's marchSteps, each asserted exact (max difference
// 0 over all four channels) against the renderer with it switched off:
// - on-the-fly gradients: lit samples apart (INCISE_LIT_SPLIT): the steps are classified in an
//   inner loop and the contributing ones lit outside it (the six fetches of the central
//   differences, Blinn-Phong); off: INCISE_NO_LIT_SPLIT;
// - precomputed (packed) gradients: the transparent prefix (INCISE_LIT_PREFIX): the steps before
//   an interval's first contributing one classified from the one-channel volume texture instead
//   of the four-channel packed one; off: INCISE_NO_LIT_PREFIX.
// No timings are asserted (bench/ has them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "io/load.h"
#include "render/clip/clip_resources.h"
#include "render/ray/ray_renderer.h"
#include "render/transfer_function.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

const char* kNoSplit = "#define INCISE_NO_LIT_SPLIT 1\n";
const char* kNoPrefix = "#define INCISE_NO_LIT_PREFIX 1\n";

// `s` drawn with the scene's lever and without it (same texture policy, same extra defines): the
// same pixels.
void expectSplitExact(const std::string& name, const Scene& s, const VolumeData& data, bool native,
                      const std::string& defines = "") {
  const ClipResources clip = resolveClipResources(s, data);
  RayRenderer on, off;
  on.setNativeTextures(native);
  off.setNativeTextures(native);
  if (!defines.empty()) on.setDiagnosticDefines(defines);
  off.setDiagnosticDefines(defines + (s.shading.precomputedGradients ? kNoPrefix : kNoSplit));
  RenderReport report, reportOff;
  const ImageRGBA a = on.render(s, data, clip, &report);
  const ImageRGBA b = off.render(s, data, clip, &reportOff);
  const double diff = test::maxDifference4(a, b);
  const long shown = test::shownPixels(a, s.render.background);
  std::printf("[ measure  ] %s (%s, %s): max difference without the lever %.3g, %ld pixels shown\n", name.c_str(),
              report.variant.c_str(), report.volumeFormat.c_str(), diff, shown);
  EXPECT_EQ(diff, 0.0) << name;
  EXPECT_EQ(report.nonFinitePixels, 0) << name;
  EXPECT_EQ(report.textureBytes, reportOff.textureBytes) << name;
  EXPECT_GT(shown, 40) << name << ": the scene must show the volume";
}

// A phantom lit by one headlight (specular weighted up so the highlight shows), perspective, 48^2.
Scene litScene(const VolumeData& data, const std::string& tf, bool precomputed) {
  Scene s = test::phantomScene(data, tf, Projection::Perspective, 0.5, 48);
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  s.shading.specular = 0.6;
  s.shading.precomputedGradients = precomputed;
  return s;
}
const char* gradients(const Scene& s) { return s.shading.precomputedGradients ? "precomputed, " : "on the fly, "; }

void sphereCut(Scene& s, const VolumeData& data, ClipTechnique t, ClipMode mode) {
  const double r = 0.5 * data.grid.diagonal() / std::sqrt(3.0);
  s.clip.technique = t;
  s.clip.mode = mode;
  s.clip.objects = {test::sphereObject(data.grid.centre() + glm::dvec3(0.3, -0.3, 0.3) * r, 0.8 * r)};
}

struct Case {
  std::string name;
  std::function<void(Scene&, const VolumeData&)> apply;
  bool needsLabels = false;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"unclipped", [](Scene&, const VolumeData&) {}});
  c.push_back({"shininess 20.5 (pow)", [](Scene& s, const VolumeData&) { s.shading.shininess = 20.5; }});
  c.push_back({"two lights", [](Scene& s, const VolumeData&) { s.shading.lights = {Light{}, test::sideLight()}; }});
  c.push_back({"no light", [](Scene& s, const VolumeData&) { s.shading.lights = {}; }});
  c.push_back({"orthographic", [](Scene& s, const VolumeData& d) {
                 s.camera.projection = Projection::Orthographic;
                 s.camera.orthoHeight = 1.2 * d.grid.diagonal();
               }});
  c.push_back({"no early termination", [](Scene& s, const VolumeData&) { s.render.earlyTermination = false; }});
  c.push_back({"analytic sphere cut",
               [](Scene& s, const VolumeData& d) { sphereCut(s, d, ClipTechnique::Analytic, ClipMode::Cut); }});
  c.push_back({"analytic sphere cut, impregnation", [](Scene& s, const VolumeData& d) {
                 sphereCut(s, d, ClipTechnique::Analytic, ClipMode::Cut);
                 s.shading.clipSurface = ClipSurfaceModel::Impregnation;
                 s.shading.layerThicknessMm = 3.0;
               }});
  c.push_back({"analytic sphere probe, skin", [](Scene& s, const VolumeData& d) {
                 sphereCut(s, d, ClipTechnique::Analytic, ClipMode::Probe);
                 s.shading.clipSurface = ClipSurfaceModel::Skin;
               }});
  c.push_back({"half-space cut, surface model", [](Scene& s, const VolumeData& d) {
                 test::clipWith(s, ClipTechnique::Analytic, ClipMode::Cut,
                                ClipShape::halfSpace(d.grid.centre(), glm::normalize(glm::dvec3(0.4, -0.7, 0.6))));
                 s.shading.clipSurface = ClipSurfaceModel::Surface;
                 s.shading.markClipSurface = true;
               }});
  c.push_back({"ray-depth sphere cut, impregnation", [](Scene& s, const VolumeData& d) {
                 sphereCut(s, d, ClipTechnique::RayDepth, ClipMode::Cut);
                 s.shading.clipSurface = ClipSurfaceModel::Impregnation;
                 s.shading.layerThicknessMm = 3.0;
               }});
  c.push_back({"ray-depth sphere probe, surface model", [](Scene& s, const VolumeData& d) {
                 sphereCut(s, d, ClipTechnique::RayDepth, ClipMode::Probe);
                 s.shading.clipSurface = ClipSurfaceModel::Surface;
               }});
  c.push_back({"voxel-distance segment cut, impregnation",
               [](Scene& s, const VolumeData&) {
                 s.clip.technique = ClipTechnique::VoxelDistance;
                 s.clip.mode = ClipMode::Cut;
                 s.clip.objects = {test::segmentObject({1})};
                 s.shading.clipSurface = ClipSurfaceModel::Impregnation;
                 s.shading.layerThicknessMm = 3.0;
               },
               true});
  // The flat loop (voxel-binary): not split, the packed texture bound as the volume as before.
  c.push_back({"voxel-binary segment probe (flat loop)",
               [](Scene& s, const VolumeData&) {
                 s.clip.technique = ClipTechnique::VoxelBinary;
                 s.clip.mode = ClipMode::Probe;
                 s.clip.objects = {test::segmentObject({1, 3})};
               },
               true});
  c.push_back({"tagging",
               [](Scene& s, const VolumeData&) {
                 SegmentStyle st;
                 st.label = 2;
                 st.tf = TransferFunction::preset("ct-bone");
                 SegmentStyle ghost;
                 ghost.label = 3;
                 ghost.visibility = SegmentVisibility::Ghosted;
                 s.segments = {st, ghost};
               },
               true});
  // Not split: gradient opacity needs the gradient at every sample; fading has its own loop.
  c.push_back({"gradient opacity (not split)",
               [](Scene& s, const VolumeData&) { s.shading.gradientOpacityModulation = true; }});
  c.push_back({"fading sphere cut (not split)", [](Scene& s, const VolumeData& d) {
                 sphereCut(s, d, ClipTechnique::Analytic, ClipMode::Cut);
                 s.clip.fadeWidthMm = 4.0;
               }});
  return c;
}

// Float textures (what `incise render` uploads below 2^26 voxels: R32F), every case: fig9 (no
// label map: the cases without segments) and the segmentation phantom (every case).
TEST(GlRayLitSplit, LitSamplesApartLeaveEveryPixelAsItWas) {
  auto ctx = test::makeTestContext();
  const std::pair<std::string, std::string> phantoms[] = {{"fig9", "fig9"}, {"segmentation", "ct-soft-tissue"}};
  for (const auto& [phantom, tf] : phantoms) {
    const VolumeData data = test::phantomData(phantom, 48);
    for (bool precomputed : {true, false})
      for (const Case& c : cases()) {
        if (c.needsLabels && !data.labels) continue;
        Scene s = litScene(data, tf, precomputed);
        c.apply(s, data);
        expectSplitExact(phantom + ", " + gradients(s) + c.name, s, data, false);
      }
  }
}

// Native textures: 8-bit data (R16) and int16 data (R16_SNORM, the 2 B/voxel lit CT).
TEST(GlRayLitSplit, LitSamplesApartLeaveNativeTexturesAsTheyWere) {
  auto ctx = test::makeTestContext();
  Phantom p = makePhantom("segmentation", 48);
  std::vector<float> v8 = p.volume.physicalFloats(), v16 = v8;
  const auto [lo, hi] = std::minmax_element(v8.begin(), v8.end());
  const float vmin = *lo, vrange = std::max(*hi - *lo, 1e-6f);
  for (float& x : v8) x = std::round((x - vmin) / vrange * 255.0f);
  for (float& x : v16) x = std::round(x);
  const VolumeData d8 = VolumeData::fromVolume(Volume::fromFloats(p.volume.grid(), std::move(v8)), p.labels);
  const VolumeData d16 = VolumeData::fromVolume(Volume::fromFloats(p.volume.grid(), std::move(v16)), p.labels);
  for (const auto* set : {&d8, &d16})
    for (bool precomputed : {true, false})
      for (const Case& c : cases()) {
        Scene s = litScene(*set, "ct-soft-tissue", precomputed);
        s.tf = defaultTransferFunction(set->values, set->range.min, set->range.max, false);
        c.apply(s, *set);
        expectSplitExact(std::string(set == &d8 ? "8-bit, " : "int16, ") + gradients(s) + c.name, s, *set, true);
      }
  // The opt-in RGBA8 packed texture (its r is not the volume's texel value: no prefix) and the
  // counting diagnostics (the same samples, steps and contributing samples per pixel).
  Scene s = litScene(d8, "ct-soft-tissue", true);
  s.tf = defaultTransferFunction(d8.values, d8.range.min, d8.range.max, false);
  expectSplitExact("8-bit, packed RGBA8 (opt-in)", s, d8, true, "#define INCISE_PACKED_RGBA8 1\n");
  expectSplitExact("8-bit, precomputed, counting diagnostics", s, d8, true, "#define INCISE_COUNT_STEPS 1\n");
  s.shading.precomputedGradients = false;
  expectSplitExact("8-bit, on the fly, counting diagnostics", s, d8, true, "#define INCISE_COUNT_STEPS 1\n");
}

// The bench's scenes on the real engine and bonsai (default transfer function, 30 / 20 degree
// framing, one headlight), both gradient kinds, native and float textures.
TEST(GlRayLitSplit, LitSamplesApartLeaveRealDataAsItWas) {
  auto ctx = test::makeTestContext();
  int sets = 0;
  for (const char* rel : {"opensciviz-engine-bonsai/engine.nii.gz", "opensciviz-engine-bonsai/bonsai.nii.gz"}) {
    if (!test::hasSharedData(rel)) continue;
    ++sets;
    const VolumeData data = VolumeData::fromVolume(loadVolume(test::sharedData(rel)));
    Scene s;
    s.tf = defaultTransferFunction(data.values, data.range.min, data.range.max, false);
    s.render.width = s.render.height = 64;
    const glm::dvec3 sp = data.grid.spacing;
    s.render.stepMm = std::min({sp.x, sp.y, sp.z});
    s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 30.0, 20.0);
    s.cameraSet = true;
    s.shading.enabled = true;
    s.shading.lights = {Light{}};
    for (bool precomputed : {true, false}) {
      s.shading.precomputedGradients = precomputed;
      for (bool native : {true, false})
        expectSplitExact(std::string(rel) + ", " + gradients(s) + (native ? "native" : "R32F"), s, data, native);
    }
  }
  if (sets == 0) GTEST_SKIP() << "no shared data (../shared/data/opensciviz-engine-bonsai)";
}

}  // namespace
}  // namespace incise
