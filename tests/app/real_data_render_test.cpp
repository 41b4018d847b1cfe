// Real data through the whole product path (scene -> loading -> clip resources -> GL),
// judged by the CPU reference: the TotalSegmentator CT with its liver and spleen cut
// away and the kidneys ghosted (issue 6), lit.
#include <gtest/gtest.h>

#include <cstdio>

#include "app/render_backend.h"
#include "app/scene_data.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

TEST(RealData, TotalSegmentatorLiverAndSpleenCutKidneysGhosted) {
  const std::string ct = "totalsegmentator-ct-mr-examples/ct/example_ct_sm.nii.gz";
  const std::string seg = "totalsegmentator-ct-mr-examples/ct/example_seg.nii.gz";
  if (!test::hasSharedData(ct) || !test::hasSharedData(seg)) GTEST_SKIP() << "no TotalSegmentator data";
  Scene s;
  s.volume.path = test::sharedData(ct);
  s.volume.labelsPath = test::sharedData(seg);
  s.tf = TransferFunction::preset("ct-soft-tissue");
  s.render.width = 96;
  s.render.height = 96;
  s.render.stepMm = 1.5;
  s.shading.enabled = true;
  s.shading.lights = {Light{}};
  LoadedScene loaded = loadSceneData(s);  // frames the camera: anterior-left, from above
  // Liver (5) and spleen (1) from their segment mesh, by depth peeling, plus the anterior
  // half of the body (a half-space) so the view reaches them; union of both, cut away.
  s.clip.technique = ClipTechnique::RayDepth;
  s.clip.mode = ClipMode::Cut;
  ClipObject organs, front;
  organs.labels = {5, 1};
  front.shape = ClipShape::halfSpace(loaded.data.grid.centre(), glm::dvec3(0, 1, 0));  // inside: anterior (y < centre)
  s.clip.objects = {organs, front};
  SegmentStyle left{3, SegmentVisibility::Ghosted, 0.25}, right{2, SegmentVisibility::Ghosted, 0.25};
  s.segments = {left, right};

  RenderReport glReport, cpuReport;
  const ImageRGBA gl = app::renderScene(s, loaded.data, "gl", "osmesa", glReport);
  const ImageRGBA cpu = app::renderScene(s, loaded.data, "cpu", "osmesa", cpuReport);
  const auto e = test::compareImages(gl, cpu, 0.1);
  std::printf("TotalSegmentator cut + ghosted: RMSE %.4f max %.3f, layers %d, GL %.0f ms, CPU %.0f ms\n", e.rmse,
              e.maxError, glReport.peelLayers, glReport.frameMs, cpuReport.frameMs);
  test::keepArtifact("totalsegmentator-liver-spleen-cut-kidneys-ghosted", gl);
  EXPECT_EQ(glReport.nonFinitePixels, 0);
  EXPECT_FALSE(e.hasNonFinite);
  EXPECT_GE(glReport.peelLayers, 2);
  // The reference integrates at dx/4 and intersects the same segment mesh exactly.
  EXPECT_LT(e.rmse, 0.02) << test::reportImages("totalsegmentator", gl, cpu, e, true);
  // Something is there: not the background alone.
  double lo = 1, hi = 0;
  for (size_t i = 0; i < gl.rgba.size(); i += 4) {
    lo = std::min(lo, double(gl.rgba[i]));
    hi = std::max(hi, double(gl.rgba[i]));
  }
  EXPECT_GT(hi - lo, 0.2);
}

}  // namespace
}  // namespace incise
