// The feature matrix over the GL ray caster (issue 11): a strength-3 covering array of the
// scene features (every pair and every triple of feature values appears in at least one
// scene), each scene drawn by GL and by the CPU reference twice:
// - against ReferenceMode::SameRepresentation (the same clip texture / tessellated mesh,
//   transfer table and gradient texture, the same step, in double) the difference is the
//   implementation error, asserted: RMSE <= 1e-3 over RGB (typically 1e-6 .. 1e-5);
// - against ReferenceMode::Exact (analytic shapes, the segment mesh, closed forms) it is the
//   representation error, printed, not asserted.
// A refused combination must be refused by GL and by the same-representation reference with
// the same message (both ask render/feature_matrix.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "render/clip/clip_resources.h"
#include "render/common/volume_textures.h"
#include "render/feature_matrix.h"
#include "render/ray/ray_renderer.h"
#include "render/reference/same_representation.h"
#include "render/slice/slice_renderer.h"
#include "tests/support/cli_support.h"
#include "tests/support/gl_test_env.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

static_assert(kReferenceTransferTableSize == kTransferTableSize,
              "the same-representation reference samples the GL transfer table size");

// The implementation bound (issue 11): GL against the same representation is float rounding.
constexpr double kImplementationRmse = 1e-3;

// ---- a covering array: every t-tuple of factor levels in at least one row (greedy, AETG-like)
struct Factor {
  const char* name;
  std::vector<const char*> levels;
};

std::vector<std::vector<int>> coveringArray(const std::vector<Factor>& factors, int strength, unsigned seed) {
  const int k = int(factors.size());
  std::vector<std::vector<int>> combos;  // factor index tuples
  std::vector<int> c(static_cast<size_t>(strength));
  auto rec = [&](auto&& self, int start, int depth) -> void {
    if (depth == strength) {
      combos.push_back(c);
      return;
    }
    for (int f = start; f < k; ++f) {
      c[size_t(depth)] = f;
      self(self, f + 1, depth + 1);
    }
  };
  rec(rec, 0, 0);
  // Uncovered level tuples per factor tuple, as a set of encoded keys.
  std::set<std::pair<size_t, long>> uncovered;
  auto encode = [&](const std::vector<int>& fs, const std::vector<int>& row) {
    long key = 0;
    for (int f : fs) key = key * 16 + row[size_t(f)];
    return key;
  };
  for (size_t ci = 0; ci < combos.size(); ++ci) {
    const auto& fs = combos[ci];
    std::vector<int> lv(fs.size(), 0);
    while (true) {
      long key = 0;
      for (size_t i = 0; i < fs.size(); ++i) key = key * 16 + lv[i];
      uncovered.insert({ci, key});
      size_t i = 0;
      while (i < fs.size() && ++lv[i] == int(factors[size_t(fs[i])].levels.size())) lv[i++] = 0;
      if (i == fs.size()) break;
    }
  }
  auto gain = [&](const std::vector<int>& row) {
    int g = 0;
    for (size_t ci = 0; ci < combos.size(); ++ci) g += int(uncovered.count({ci, encode(combos[ci], row)}));
    return g;
  };
  std::mt19937 rng(seed);
  std::vector<std::vector<int>> rows;
  while (!uncovered.empty()) {
    // Seed each candidate with an uncovered tuple, fill the other factors greedily in random order.
    const auto first = *uncovered.begin();
    std::vector<int> best;
    int bestGain = -1;
    for (int cand = 0; cand < 20; ++cand) {
      std::vector<int> row(size_t(k), -1);
      auto it = uncovered.begin();
      std::advance(it, long(rng() % std::min<size_t>(uncovered.size(), 64)));
      const auto target = cand == 0 ? first : *it;
      long key = target.second;
      const auto& fs = combos[target.first];
      for (size_t i = fs.size(); i-- > 0;) {
        row[size_t(fs[i])] = int(key % 16);
        key /= 16;
      }
      std::vector<int> order(static_cast<size_t>(k));
      for (int f = 0; f < k; ++f) order[size_t(f)] = f;
      std::shuffle(order.begin(), order.end(), rng);
      for (int f : order) {
        if (row[size_t(f)] >= 0) continue;
        int bestLevel = 0, bestLevelGain = -1;
        for (int l = 0; l < int(factors[size_t(f)].levels.size()); ++l) {
          std::vector<int> trial = row;
          trial[size_t(f)] = l;
          for (int& v : trial)
            if (v < 0) v = 0;  // unset factors count as level 0 for the estimate
          const int g = gain(trial);
          if (g > bestLevelGain) {
            bestLevelGain = g;
            bestLevel = l;
          }
        }
        row[size_t(f)] = bestLevel;
      }
      const int g = gain(row);
      if (g > bestGain) {
        bestGain = g;
        best = row;
      }
    }
    for (size_t ci = 0; ci < combos.size(); ++ci) uncovered.erase({ci, encode(combos[ci], best)});
    rows.push_back(best);
  }
  return rows;
}

// ---- the features of a ray-caster scene
enum F {
  kTechnique,
  kObject,
  kObjects,
  kMode,
  kTagging,
  kMaterial,
  kSmooth,
  kShading,
  kClipSurface,
  kWeight,
  kProjection,
  kGradientOpacity,
  kLights,
  kFade,  // the last two: covered pairwise (the triples leave them out to fit the time)
  kExplode
};
const std::vector<Factor>& factors() {
  static const std::vector<Factor> f = {
      {"technique", {"none", "analytic", "ray-depth", "voxel-binary", "voxel-distance"}},
      {"object", {"sphere", "box", "segment"}},
      {"objects", {"one", "union", "intersection"}},
      {"mode", {"probe", "cut"}},
      {"tagging", {"off", "shown", "clipped", "ghosted"}},
      {"material", {"colour", "tf"}},
      {"smooth", {"off", "on"}},
      {"shading", {"off", "precomputed", "central"}},
      {"clip_surface", {"none", "skin", "impregnation", "surface"}},
      {"weight", {"step", "linear", "smooth"}},
      {"projection", {"perspective", "orthographic"}},
      {"gradient_opacity", {"off", "on"}},
      {"lights", {"one", "two"}},
      {"fade", {"off", "on"}},
      {"explode", {"off", "on"}},
  };
  return f;
}

std::string rowLabel(const std::vector<int>& row, const std::vector<Factor>& table = factors()) {
  std::ostringstream o;
  for (size_t f = 0; f < row.size(); ++f)
    o << (f ? " " : "") << table[f].name << "=" << table[f].levels[size_t(row[f])];
  return o.str();
}

Scene sceneFor(const VolumeData& data, const std::vector<int>& row, int pixels) {
  Scene s = test::phantomScene(data, "ct-soft-tissue",
                               row[kProjection] ? Projection::Orthographic : Projection::Perspective, 2.0, pixels);
  s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal(), 30.0, 20.0);
  s.camera.projection = row[kProjection] ? Projection::Orthographic : Projection::Perspective;
  s.render.earlyTermination = 1.0 / 512;
  s.render.renderer = RendererChoice::Ray;  // the matrix of the ray caster
  ClipSettings& c = s.clip;
  c.technique = enumFromName<ClipTechnique>(factors()[kTechnique].levels[size_t(row[kTechnique])]);
  c.mode = row[kMode] ? ClipMode::Cut : ClipMode::Probe;
  ClipObject o;
  o.sdfSpacingMm = 4.0;
  if (row[kObject] == 0) o.shape = ClipShape::sphere({0, -40, 20}, 45);
  if (row[kObject] == 1) o.shape = ClipShape::box({10, 0, 10}, {40, 50, 30});
  if (row[kObject] == 2) o.labels = {2, 3};
  c.objects.push_back(o);
  if (row[kObjects] > 0) {
    ClipObject second;
    second.sdfSpacingMm = 4.0;
    second.shape = ClipShape::sphere({20, 10, -10}, 40);
    c.objects.push_back(second);
    c.combine = row[kObjects] == 1 ? ClipCombine::Union : ClipCombine::Intersection;
  }
  if (row[kFade]) c.fadeWidthMm = 8.0;
  if (row[kExplode]) c.explodeOffsetMm = glm::dvec3(0, 0, 30);
  if (row[kTagging]) {
    SegmentStyle liver;
    liver.label = 2;
    if (row[kMaterial] == 0)
      liver.colour = glm::dvec3(0.9, 0.2, 0.2);
    else
      liver.tf = TransferFunction::preset("ct-bone");
    s.segments.push_back(liver);
    SegmentStyle kidney;
    kidney.label = 3;
    kidney.colour = glm::dvec3(0.2, 0.4, 0.9);
    s.segments.push_back(kidney);
    SegmentStyle bowel;
    bowel.label = 4;
    bowel.visibility = row[kTagging] == 1   ? SegmentVisibility::Shown
                       : row[kTagging] == 2 ? SegmentVisibility::Clipped
                                            : SegmentVisibility::Ghosted;
    s.segments.push_back(bowel);
    s.smoothSegmentBoundaries = row[kSmooth] == 1;
  }
  Shading& sh = s.shading;
  sh.enabled = row[kShading] > 0;
  sh.precomputedGradients = row[kShading] == 1;
  sh.gradientOpacityModulation = row[kGradientOpacity] == 1;
  if (row[kLights] == 1) sh.lights = {Light{}, test::sideLight()};
  sh.clipSurface = ClipSurfaceModel(row[kClipSurface]);
  sh.weight = WeightFunction(row[kWeight]);
  sh.layerThicknessMm = 6.0;
  return s;
}

struct Outcome {
  std::optional<ImageRGBA> image;
  std::string refusal;
};

// Every row of a covering array: GL and the same-representation reference agree within the
// bound, or both refuse with the matrix's message. Prints both errors per row.
int checkRows(const std::vector<std::vector<int>>& rows, const char* what) {
  auto ctx = test::makeTestContext();
  VolumeData data = test::phantomData("segmentation", 32);
  data.computeSegmentDistances({2, 3, 4});
  const int pixels = 40;
  std::printf("feature matrix: %zu scenes cover %s (phantom 32^3, %dx%d, dx 2 mm)\n", rows.size(), what, pixels,
              pixels);
  RayRenderer gl;
  std::map<std::string, std::shared_ptr<ClipResources>> cache;  // resolved clip geometry by clip setting
  int drawn = 0, refused = 0;
  double worstImpl = 0.0;
  for (const auto& row : rows) {
    const std::string label = rowLabel(row);
    SCOPED_TRACE(label);
    const Scene scene = sceneFor(data, row, pixels);
    std::shared_ptr<ClipResources> res = std::make_shared<ClipResources>();
    if (scene.clip.enabled()) {
      const std::string key =
          std::to_string(row[kTechnique]) + "/" + std::to_string(row[kObject]) + "/" + std::to_string(row[kObjects]);
      auto& slot = cache[key];
      if (!slot) slot = std::make_shared<ClipResources>(resolveClipResources(scene, data, 48));
      res = slot;
    }
    Outcome g, same;
    RenderReport report;
    try {
      g.image = gl.render(scene, data, *res, &report);
    } catch (const std::invalid_argument& e) {
      g.refusal = e.what();
    }
    try {
      same.image = renderReference(scene, data, *res, ReferenceMode::SameRepresentation);
    } catch (const std::invalid_argument& e) {
      same.refusal = e.what();
    }
    if (!g.image || !same.image) {
      ++refused;
      EXPECT_EQ(g.refusal, same.refusal) << "GL and the same-representation reference refuse alike";
      EXPECT_FALSE(g.refusal.empty());
      const auto fr = featureRefusal(scene, FeatureRenderer::Ray);
      EXPECT_TRUE(fr.has_value()) << "refused outside the feature matrix: " << g.refusal << " / " << same.refusal;
      if (fr) {
        EXPECT_EQ(fr->message, g.refusal);
      }
      std::printf("  refused  %s\n           %s\n", label.c_str(), g.refusal.c_str());
      continue;
    }
    ++drawn;
    EXPECT_EQ(report.intervalOverflowPixels, 0);
    EXPECT_EQ(report.capHitPixels, 0);
    const ImageRGBA exact = renderReference(scene, data, *res, ReferenceMode::Exact, nullptr, {});
    const test::ImageError impl = test::compareImages(*g.image, *same.image);
    const test::ImageError repr = test::compareImages(*g.image, exact);
    worstImpl = std::max(worstImpl, impl.rmse);
    EXPECT_FALSE(impl.hasNonFinite);
    EXPECT_LE(impl.rmse, kImplementationRmse)
        << test::reportImages("feature-matrix", *g.image, *same.image, impl, impl.rmse > kImplementationRmse);
    std::printf("  drawn    impl %.1e (max %.1e)  repr %.1e  %s\n", impl.rmse, impl.maxError, repr.rmse, label.c_str());
  }
  std::printf("feature matrix: %d drawn (worst implementation RMSE %.2e, bound %.0e), %d refused\n", drawn, worstImpl,
              kImplementationRmse, refused);
  return drawn;
}

// Every triple of values of 13 features (all but fade and explode, which the pairs cover).
TEST(FeatureMatrix, EveryTripleOfFeaturesIsDrawnWithinTheImplementationBoundOrRefusedByBoth) {
  std::vector<Factor> drawable = factors();
  drawable.resize(kFade);
  auto rows = coveringArray(drawable, 3, 11);
  for (auto& r : rows) r.resize(factors().size(), 0);  // fade and explode off
  const int drawn = checkRows(rows, "every triple of the 13 features the ray caster draws");
  EXPECT_GE(drawn, int(rows.size()) * 3 / 4);  // only analytic clipping of a segment is refused
}

// Every pair of values of all 15 features, fade and explode included.
TEST(FeatureMatrix, EveryPairOfFeaturesWithFadeAndExplodeIsDrawnWithinTheBoundOrRefusedByBoth) {
  const auto rows = coveringArray(factors(), 2, 13);
  EXPECT_GT(checkRows(rows, "every pair of the 15 features"), 0);
}

// The covering array really covers: every triple of levels of any three features is in a row.
TEST(FeatureMatrix, CoveringArrayHoldsEveryTriple) {
  const std::vector<Factor> f = {{"a", {"0", "1", "2"}},
                                 {"b", {"0", "1"}},
                                 {"c", {"0", "1", "2", "3"}},
                                 {"d", {"0", "1"}},
                                 {"e", {"0", "1", "2"}}};
  const auto rows = coveringArray(f, 3, 5);
  for (int x = 0; x < 5; ++x)
    for (int y = x + 1; y < 5; ++y)
      for (int z = y + 1; z < 5; ++z)
        for (size_t lx = 0; lx < f[size_t(x)].levels.size(); ++lx)
          for (size_t ly = 0; ly < f[size_t(y)].levels.size(); ++ly)
            for (size_t lz = 0; lz < f[size_t(z)].levels.size(); ++lz) {
              bool found = false;
              for (const auto& r : rows)
                found = found || (r[size_t(x)] == int(lx) && r[size_t(y)] == int(ly) && r[size_t(z)] == int(lz));
              EXPECT_TRUE(found) << x << y << z << " " << lx << ly << lz;
            }
  EXPECT_LT(rows.size(), size_t(3 * 4 * 3 * 2));  // smaller than the product of the three largest... times two
}

// The surface model's layer is classified as the volume is (volume tagging included): the
// reference drew it with the untagged transfer function (issue 11 measured RMSE 0.0096 for
// any technique + tagging + surface) - a reference bug, fixed in reference_renderer.cpp.
TEST(FeatureMatrix, SurfaceLayerIsClassifiedWithTheSegmentStyles) {
  auto ctx = test::makeTestContext();
  VolumeData data = test::phantomData("segmentation", 32);
  std::vector<int> row(factors().size(), 0);
  row[kTechnique] = 1;  // analytic
  row[kMode] = 1;       // cut
  row[kTagging] = 2;    // bowel clipped, liver and kidney recoloured
  row[kShading] = 2;    // central differences: the exact reference is the same representation here
  row[kClipSurface] = 3;
  const Scene scene = sceneFor(data, row, 48);
  const ClipResources res = resolveClipResources(scene, data, 48);
  RayRenderer gl;
  const ImageRGBA g = gl.render(scene, data, res, nullptr);
  const ImageRGBA exact = renderReference(scene, data, res, ReferenceMode::Exact, nullptr,
                                          ReferenceOptions{scene.render.stepMm, scene.render.earlyTermination, 0});
  const test::ImageError e = test::compareImages(g, exact);
  EXPECT_LT(e.rmse, kImplementationRmse) << test::reportImages("tagging-surface", g, exact, e, e.rmse > 1e-3);
}

// Cut an organ, tag the others, light the cut (issue 11; refused before): the surface model's
// layer on a segment clip object lies on the label map's own boundary, where the label a point
// reads is float rounding. The layer takes its segment style just behind the clip surface, at
// the midpoint of the interval's first step (docs/conventions.md), in GL and in the reference.
TEST(FeatureMatrix, SurfaceLayerOnASegmentClipWithTaggingAgreesWithTheReference) {
  auto ctx = test::makeTestContext();
  VolumeData data = test::phantomData("segmentation", 48);
  data.computeSegmentDistances({2, 3, 4});
  RayRenderer gl;
  for (int technique : {2, 4})  // ray-depth, voxel-distance
    for (int mode : {0, 1})
      for (int smooth : {0, 1}) {
        std::vector<int> row(factors().size(), 0);
        row[kTechnique] = technique;
        row[kObject] = 2;  // labels 2 and 3
        row[kMode] = mode;
        row[kTagging] = 2;  // liver and kidney recoloured, bowel clipped
        row[kSmooth] = smooth;
        row[kShading] = 1;
        row[kClipSurface] = 3;
        Scene scene = sceneFor(data, row, 64);
        scene.render.stepMm = 1.0;
        const std::string label = rowLabel(row);
        ASSERT_FALSE(featureRefusal(scene, FeatureRenderer::Ray).has_value()) << label;
        const ClipResources res = resolveClipResources(scene, data, 48);
        RenderReport report;
        const ImageRGBA g = gl.render(scene, data, res, &report);
        const ImageRGBA same = renderReference(scene, data, res, ReferenceMode::SameRepresentation);
        const test::ImageError e = test::compareImages(g, same);
        std::printf("[ measure  ] %s: implementation RMSE %.1e (max %.1e)\n", label.c_str(), e.rmse, e.maxError);
        EXPECT_LE(e.rmse, kImplementationRmse)
            << label << " " << test::reportImages("segment-tagging-surface", g, same, e, e.rmse > kImplementationRmse);
        EXPECT_EQ(report.intervalOverflowPixels, 0) << label;
      }
}

// The slice renderer refuses from the same table, with the table's message.
TEST(FeatureMatrix, SliceRendererRefusesFromTheMatrix) {
  int checked = 0;
  for (const auto& rule : featureRules()) {
    if (rule.renderer != FeatureRenderer::Slice || rule.kind != FeatureRule::Kind::Refusal) continue;
    // Find a scene the rule applies to among a few candidates.
    std::vector<Scene> candidates;
    for (ClipTechnique t : {ClipTechnique::Analytic, ClipTechnique::Multipass, ClipTechnique::SingleBoundary,
                            ClipTechnique::InverseZ, ClipTechnique::VoxelBinary, ClipTechnique::VoxelDistance})
      for (ClipSurfaceModel m :
           {ClipSurfaceModel::None, ClipSurfaceModel::Skin, ClipSurfaceModel::Impregnation, ClipSurfaceModel::Surface})
        for (int extra = 0; extra < 5; ++extra) {
          Scene s;
          s.render.renderer = RendererChoice::Slice;
          s.clip.technique = t;
          ClipObject o;
          o.shape = ClipShape::sphere({0, 0, 0}, 20);
          s.clip.objects.push_back(o);
          s.shading.enabled = true;
          s.shading.clipSurface = m;
          if (extra == 1) s.clip.fadeWidthMm = 4.0;
          if (extra == 2) s.segments.push_back(SegmentStyle{});
          if (extra == 3) s.clip.objects.push_back(o);  // two clip objects
          if (extra == 4) s.clip.mode = s.clip.mode == ClipMode::Cut ? ClipMode::Probe : ClipMode::Cut;
          candidates.push_back(s);
        }
    bool found = false;
    for (const Scene& s : candidates) {
      if (!rule.applies(s)) continue;
      const auto fr = featureRefusal(s, FeatureRenderer::Slice);
      ASSERT_TRUE(fr.has_value());
      try {
        SliceRenderer::variantFor(s);
        ADD_FAILURE() << "the slice renderer drew " << rule.summary;
      } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), fr->message);
      }
      found = true;
      break;
    }
    EXPECT_TRUE(found) << "no candidate scene for " << rule.summary;
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

// ---- the slice renderer (issue 11): the same covering arrays over its features, GL against
// renderSliceSameRepresentation (render/reference/same_representation_slice.h).
enum SF {
  kSTechnique,
  kSObject,
  kSObjects,
  kSMode,
  kSTagging,
  kSMaterial,
  kSSmooth,
  kSShading,
  kSClipSurface,
  kSWeight,
  kSProjection,
  kSGradientOpacity,
  kSLights,
  kSFade,  // the last two: covered pairwise
  kSExplode
};
// The ray caster's factors with the slice renderer's techniques (the other factors line up
// one to one).
const std::vector<Factor>& sliceFactors() {
  static const std::vector<Factor> f = [] {
    std::vector<Factor> t = factors();
    t[kTechnique].levels = {"none",        "single-boundary", "two-pass",     "depth-shift",   "inverse-z",
                            "shadow-test", "multipass",       "voxel-binary", "voxel-distance"};
    return t;
  }();
  return f;
}

// The ray caster's scene for the same feature values (the factors line up one to one), drawn
// by the slice renderer.
Scene sliceSceneFor(const VolumeData& data, const std::vector<int>& row, int pixels) {
  std::vector<int> rayRow(factors().size(), 0);
  for (int f = kSObject; f <= kSExplode; ++f) rayRow[size_t(f)] = row[size_t(f)];
  Scene s = sceneFor(data, rayRow, pixels);
  s.render.renderer = RendererChoice::Slice;
  s.render.earlyTermination = 0.0;  // the slice renderer composites every slice
  s.clip.technique = enumFromName<ClipTechnique>(sliceFactors()[kSTechnique].levels[size_t(row[kSTechnique])]);
  return s;
}

// The row made drawable by the slice renderer: the one mode of two-pass, depth shift and the
// 1/z mapping, one clip object for the convex techniques, fading and exploding with voxel
// clipping only and without a clip-surface model, and the clip-surface model a technique
// draws (refusals: render/feature_matrix.cpp). The covering array's own rows test the
// refusals; these, added to them, put every technique's drawable pairs in front of the judge.
std::vector<int> drawableSliceRow(std::vector<int> row) {
  const int t = row[kSTechnique];
  enum { kNone, kSingle, kTwoPass, kShift, kInverse, kShadow, kMulti, kBinary, kDistance };
  const bool convex = t >= kSingle && t <= kShadow, voxel = t == kBinary || t == kDistance;
  if (t == kTwoPass || t == kInverse) row[kSMode] = 1;
  if (t == kShift) row[kSMode] = 0;
  if (convex) row[kSObjects] = 0;
  if (!voxel) row[kSFade] = row[kSExplode] = 0;
  const int skin = 1, impregnation = 2, surface = 3;
  if (row[kSFade] || row[kSExplode]) row[kSClipSurface] = 0;
  if (row[kSClipSurface] == impregnation && t == kBinary) row[kSClipSurface] = skin;
  if (row[kSClipSurface] == surface && (voxel || t == kInverse || (t == kShadow && row[kSMode] == 1)))
    row[kSClipSurface] = skin;
  return row;
}

// The covering array's rows and their drawable repairs, without repeats.
std::vector<std::vector<int>> withDrawableSliceRows(const std::vector<std::vector<int>>& rows) {
  std::vector<std::vector<int>> out = rows;
  std::set<std::vector<int>> seen(rows.begin(), rows.end());
  for (const auto& r : rows)
    if (const auto d = drawableSliceRow(r); seen.insert(d).second) out.push_back(d);
  return out;
}

// Every row: the GL slice renderer and its same-representation reference agree within the
// bound, or both refuse with the matrix's message. Prints both errors; returns the number
// drawn and the worst implementation RMSE per technique.
int checkSliceRows(const std::vector<std::vector<int>>& rows, const char* what,
                   std::map<std::string, double>* worstPerTechnique = nullptr) {
  auto ctx = test::makeTestContext();
  VolumeData data = test::phantomData("segmentation", 32);
  data.computeSegmentDistances({2, 3, 4});
  const int pixels = 40;
  std::printf("slice feature matrix: %zu scenes cover %s (phantom 32^3, %dx%d, dx 2 mm)\n", rows.size(), what, pixels,
              pixels);
  SliceRenderer gl;
  std::map<std::string, std::shared_ptr<ClipResources>> cache;
  std::map<std::string, double> worst;
  int drawn = 0, refused = 0;
  for (const auto& row : rows) {
    const std::string label = rowLabel(row, sliceFactors());
    SCOPED_TRACE(label);
    const Scene scene = sliceSceneFor(data, row, pixels);
    std::shared_ptr<ClipResources> res = std::make_shared<ClipResources>();
    if (scene.clip.enabled()) {
      const bool voxel = isVoxelTechnique(scene.clip.technique);
      const std::string key = std::string(voxel ? "voxel" : "mesh") + "/" + std::to_string(row[kSObject]) + "/" +
                              std::to_string(row[kSObjects]);
      auto& slot = cache[key];
      if (!slot) slot = std::make_shared<ClipResources>(resolveClipResources(scene, data, 48));
      res = slot;
    }
    Outcome g, same;
    RenderReport report;
    try {
      g.image = gl.render(scene, data, res->gl, &report);
    } catch (const std::invalid_argument& e) {
      g.refusal = e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "the GL slice renderer failed: " << e.what();
      continue;
    }
    try {
      same.image = renderReference(scene, data, *res, ReferenceMode::SameRepresentation);
    } catch (const std::invalid_argument& e) {
      same.refusal = e.what();
    }
    if (!g.image || !same.image) {
      ++refused;
      EXPECT_EQ(g.refusal, same.refusal) << "GL and the same-representation reference refuse alike";
      EXPECT_FALSE(g.refusal.empty());
      const auto fr = featureRefusal(scene, FeatureRenderer::Slice);
      EXPECT_TRUE(fr.has_value()) << "refused outside the feature matrix: " << g.refusal << " / " << same.refusal;
      if (fr) {
        EXPECT_EQ(fr->message, g.refusal);
      }
      std::printf("  refused  %s\n           %s\n", label.c_str(), g.refusal.c_str());
      continue;
    }
    ++drawn;
    EXPECT_EQ(report.capHitPixels, 0);
    const ImageRGBA exact = renderReference(scene, data, *res, ReferenceMode::Exact, nullptr, {});
    const test::ImageError impl = test::compareImages(*g.image, *same.image);
    const test::ImageError repr = test::compareImages(*g.image, exact);
    const std::string tech = sliceFactors()[kSTechnique].levels[size_t(row[kSTechnique])];
    worst[tech] = std::max(worst[tech], impl.rmse);
    EXPECT_FALSE(impl.hasNonFinite);
    EXPECT_LE(impl.rmse, kImplementationRmse)
        << test::reportImages("slice-feature-matrix", *g.image, *same.image, impl, impl.rmse > kImplementationRmse);
    std::printf("  drawn    impl %.1e (max %.1e)  repr %.1e  %s\n", impl.rmse, impl.maxError, repr.rmse, label.c_str());
  }
  double worstAll = 0.0;
  for (const auto& [tech, e] : worst) {
    std::printf("slice feature matrix: worst implementation RMSE %-16s %.2e\n", tech.c_str(), e);
    worstAll = std::max(worstAll, e);
  }
  std::printf("slice feature matrix: %d drawn (worst implementation RMSE %.2e, bound %.0e), %d refused\n", drawn,
              worstAll, kImplementationRmse, refused);
  if (worstPerTechnique) *worstPerTechnique = worst;
  return drawn;
}

// Every pair of values of all 15 slice-renderer features, fade and explode included.
TEST(FeatureMatrix, SliceRendererEveryPairOfFeaturesIsDrawnWithinTheBoundOrRefusedByBoth) {
  const auto rows = withDrawableSliceRows(coveringArray(sliceFactors(), 2, 17));
  std::map<std::string, double> worst;
  EXPECT_GT(checkSliceRows(rows, "every pair of the 15 slice-renderer features", &worst), int(rows.size()) / 3);
  for (const char* t : {"none", "single-boundary", "two-pass", "depth-shift", "inverse-z", "shadow-test", "multipass",
                        "voxel-binary", "voxel-distance"})
    EXPECT_TRUE(worst.count(t)) << "no " << t << " scene was drawn";
}

// Every triple of values of the 13 slice-renderer features that are not fade and explode.
TEST(FeatureMatrix, SliceRendererEveryTripleOfFeaturesIsDrawnWithinTheBoundOrRefusedByBoth) {
  std::vector<Factor> drawable = sliceFactors();
  drawable.resize(kSFade);
  auto rows = coveringArray(drawable, 3, 19);
  for (auto& r : rows) r.resize(sliceFactors().size(), 0);  // fade and explode off
  rows = withDrawableSliceRows(rows);
  EXPECT_GT(checkSliceRows(rows, "every triple of the 13 slice-renderer features (and their drawable repairs)"),
            int(rows.size()) / 3);
}

// One slice scene of the matrix against its same-representation reference, GL drawn by `gl`.
test::ImageError sliceAgainstSameRepresentation(SliceRenderer& gl, const Scene& scene, const VolumeData& data,
                                                const ClipResources& res, const char* name) {
  const ImageRGBA g = gl.render(scene, data, res.gl, nullptr);
  const ImageRGBA same = renderReference(scene, data, res, ReferenceMode::SameRepresentation);
  const test::ImageError e = test::compareImages(g, same);
  std::printf("%-48s implementation RMSE %.1e (max %.1e)\n", name, e.rmse, e.maxError);
  EXPECT_LE(e.rmse, kImplementationRmse) << test::reportImages(name, g, same, e, e.rmse > kImplementationRmse);
  return e;
}

// Found by the slice matrix: a SliceRenderer made each technique once, for the mode of the
// first scene it drew, so single boundary, the shadow test and voxel clipping kept that
// mode's depth test or inversion for every later scene (RMSE 0.19 - 0.25 against the
// reference, as large as the clip itself). Now one technique per technique and mode.
TEST(FeatureMatrix, SliceRendererDrawsEachSceneInItsOwnClipMode) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 32);
  SliceRenderer gl;  // one renderer for all scenes, as the viewer and the study use it
  for (const char* technique : {"single-boundary", "shadow-test", "voxel-binary", "voxel-distance"}) {
    std::vector<int> row(sliceFactors().size(), 0);
    for (size_t l = 0; l < sliceFactors()[kSTechnique].levels.size(); ++l)
      if (std::string(sliceFactors()[kSTechnique].levels[l]) == technique) row[kSTechnique] = int(l);
    Scene scene = sliceSceneFor(data, row, 32);
    const ClipResources res = resolveClipResources(scene, data, 48);
    for (ClipMode mode : {ClipMode::Probe, ClipMode::Cut}) {
      scene.clip.mode = mode;
      sliceAgainstSameRepresentation(gl, scene, data, res,
                                     (std::string(technique) + (mode == ClipMode::Cut ? " cut" : " probe")).c_str());
    }
  }
}

// Found by the slice matrix: the skin and surface models' face depth and normal textures of
// the convex techniques sat on the units of volume tagging's label map and segment tables
// (UNIT_SLICE_PASS0/1 = UNIT_LABELS / UNIT_TAG_TRANSFER), so a tagged scene with skin or the
// surface model failed with GL_INVALID_OPERATION (two sampler types on one unit). They have
// their own units now (UNIT_SLICE_FACE_DEPTH / _NORMALS).
TEST(FeatureMatrix, SliceRendererLightsConvexClipSurfacesOfTaggedScenes) {
  auto ctx = test::makeTestContext();
  VolumeData data = test::phantomData("segmentation", 32);
  SliceRenderer gl;
  for (int model : {1, 3}) {  // skin, surface
    std::vector<int> row(sliceFactors().size(), 0);
    row[kSTechnique] = 1;  // single boundary, probing the sphere
    row[kSTagging] = 3;    // recoloured liver and kidney, ghosted bowel
    row[kSShading] = 2;
    row[kSClipSurface] = model;
    const Scene scene = sliceSceneFor(data, row, 32);
    const ClipResources res = resolveClipResources(scene, data, 48);
    sliceAgainstSameRepresentation(gl, scene, data, res,
                                   model == 1 ? "tagged, skin, single boundary" : "tagged, surface, single boundary");
  }
}

// docs/conventions.md: the far plane bounds no ray. The slice renderer stopped its slices at
// it (and clamped the clip faces behind it to it), while the ray caster and the reference
// march through the whole volume: with the far plane through the middle of the volume the far
// half was missing (measured RMSE 9.3e-3 unclipped, 1.9e-2 with multipass, against the same scene
// with the far plane behind the volume). Now the slices go through it, as the rays do.
TEST(FeatureMatrix, SliceRendererMarchesThroughTheFarPlaneAsTheRaysDo) {
  auto ctx = test::makeTestContext();
  const VolumeData data = test::phantomData("segmentation", 32);
  SliceRenderer gl;
  for (int technique : {0, 6}) {  // no clip, multipass
    std::vector<int> row(sliceFactors().size(), 0);
    row[kSTechnique] = technique;
    row[kSMode] = 1;  // cut the sphere
    row[kSShading] = 2;
    Scene scene = sliceSceneFor(data, row, 32);
    const ClipResources res = resolveClipResources(scene, data, 48);
    const ImageRGBA behind = gl.render(scene, data, res.gl, nullptr);
    scene.camera.farMm = glm::length(data.grid.centre() - scene.camera.frame().eye);  // through the middle
    const ImageRGBA through = gl.render(scene, data, res.gl, nullptr);
    const test::ImageError e = test::compareImages(through, behind);
    std::printf("far plane through the volume vs behind it (%s): RMSE %.1e\n", technique ? "multipass" : "no clip",
                e.rmse);
    EXPECT_LE(e.rmse, kImplementationRmse) << test::reportImages("far-plane", through, behind, e, true);
    sliceAgainstSameRepresentation(gl, scene, data, res,
                                   technique ? "far plane in the volume, multipass" : "far plane in the volume");
    // The ray reference marches through it too: the slice image is the exact one up to slice sampling.
    const test::ImageError exact =
        test::compareImages(through, renderReference(scene, data, res, ReferenceMode::Exact));
    EXPECT_LT(exact.rmse, 0.02);
  }
}

// Found by the slice matrix (every triple): the reference took the depth images as exact
// ray/mesh intersections at the pixel centre. At a silhouette of the segment mesh a pixel
// centre 0.0002 px inside a triangle edge met the surface twice within 0.03 mm; GL's
// rasterizer, on vertices snapped to 1/256 pixel, did not cover it, so single-boundary probing
// showed the volume there in the reference only (that pixel 0.157 off, RMSE 3.0e-3). The
// reference now covers pixels as the rasterizer does (same_representation_slice.cpp).
TEST(FeatureMatrix, SliceReferenceCoversSilhouettePixelsAsTheRasterizerDoes) {
  auto ctx = test::makeTestContext();
  VolumeData data = test::phantomData("segmentation", 32);
  data.computeSegmentDistances({2, 3, 4});
  std::vector<int> row(sliceFactors().size(), 0);
  row[kSTechnique] = 1;  // single boundary, probing the segment mesh
  row[kSObject] = 2;
  row[kSSmooth] = 1;
  row[kSShading] = 1;
  row[kSWeight] = 1;
  row[kSProjection] = 1;  // orthographic
  const Scene scene = sliceSceneFor(data, row, 40);
  const ClipResources res = resolveClipResources(scene, data, 48);
  SliceRenderer gl;
  const test::ImageError e =
      sliceAgainstSameRepresentation(gl, scene, data, res, "segment silhouette, single boundary");
  EXPECT_LE(e.maxError, 1e-4);  // every pixel, the silhouette's included
}

// The speed levers (scissor boxes, empty-space skipping, multipass in one sweep) change no
// pixel: with them off (the paper's renderer: one sweep per depth pair) GL still agrees with the
// same reference, which knows nothing of them.
TEST(FeatureMatrix, SliceRendererWithoutItsSpeedLeversAgreesWithTheSameReference) {
  auto ctx = test::makeTestContext();
  VolumeData data = test::phantomData("segmentation", 32);
  data.computeSegmentDistances({2, 3, 4});
  SliceRenderer paper;
  paper.setLevers(false);
  for (int technique : {6, 8, 1}) {  // multipass, voxel-distance, single boundary
    std::vector<int> row(sliceFactors().size(), 0);
    row[kSTechnique] = technique;
    row[kSObject] = technique == 6 ? 2 : 0;  // the segment mesh: several depth pairs per pixel
    row[kSObjects] = technique == 6 ? 1 : 0;
    row[kSTagging] = 3;
    row[kSShading] = 2;
    row[kSClipSurface] = 2;  // impregnation: multipass finds each fragment's pair when merged
    const Scene scene = sliceSceneFor(data, row, 32);
    const ClipResources res = resolveClipResources(scene, data, 48);
    const char* name = technique == 6   ? "levers off: multipass, segment + sphere"
                       : technique == 8 ? "levers off: voxel-distance"
                                        : "levers off: single boundary";
    sliceAgainstSameRepresentation(paper, scene, data, res, name);
  }
}

// The command line: a slice-renderer scene drawn by GL and by `--backend cpu --reference
// same-representation` (which used to refuse slice scenes) agree to the PNG's 8 bits.
TEST(FeatureMatrix, CommandLineSliceSceneAgreesWithItsSameRepresentationReference) {
  const auto dir = test::scratchDir("feature-matrix-slice");
  const std::string scene = (dir / "multipass.json").string();
  std::ofstream(scene) << R"({"incise_scene": 1, "volume": {"phantom": "segmentation", "phantom_size": 24},
    "render": {"width": 24, "height": 24, "step_mm": 2.0, "renderer": "slice"},
    "shading": {"enabled": true, "clip_surface": "surface"},
    "clip": {"technique": "multipass", "mode": "cut",
             "objects": [{"shape": "sphere", "centre": [0, -20, 0], "radius": 25}]}})";
  const auto gl = test::runIncise("render --scene " + scene + " --out " + (dir / "gl.png").string());
  const auto cpu = test::runIncise("render --scene " + scene + " --backend cpu --reference same-representation --out " +
                                   (dir / "cpu.png").string());
  ASSERT_EQ(gl.code, 0) << gl.output;
  ASSERT_EQ(cpu.code, 0) << cpu.output;
  const ImageRGBA a = readPng(dir / "gl.png"), b = readPng(dir / "cpu.png");
  const test::ImageError e = test::compareImages(a, b);
  std::printf("command line, slice multipass + surface model: GL vs same-representation RMSE %.1e (max %.1e)\n", e.rmse,
              e.maxError);
  EXPECT_LE(e.maxError, 1.0 / 255.0 + 1e-6) << test::reportImages("cli-slice", a, b, e, true);
  long drawn = 0;  // not an empty picture: pixels other than the corner's background
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) drawn += std::abs(a.at(x, y)[0] - a.at(0, 0)[0]) > 0.05f;
  EXPECT_GT(drawn, 24 * 24 / 10);
}

// docs/feature-matrix.md holds the generated table (`incise features --markdown`) verbatim.
TEST(FeatureMatrix, DocumentationIsCurrent) {
  std::ifstream in(std::string(INCISE_SOURCE_DIR) + "/docs/feature-matrix.md");
  ASSERT_TRUE(in) << "docs/feature-matrix.md";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::string begin = "<!-- generated by `incise features --markdown`: begin -->\n";
  const std::string end = "<!-- generated: end -->";
  const size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), featureMatrixMarkdown())
      << "regenerate the section with `incise features --markdown`";
}

// The command line: --reference picks the mode and is saved with the scene; a scene the ray
// caster refuses is refused by the same-representation reference with the same message.
TEST(FeatureMatrix, CommandLineReferenceModeIsSavedAndRefusesLikeGl) {
  const auto dir = test::scratchDir("feature-matrix");
  const std::string scene = (dir / "fade.json").string();
  std::ofstream(scene) << R"({"incise_scene": 1, "volume": {"phantom": "segmentation", "phantom_size": 24},
    "render": {"width": 24, "height": 24, "step_mm": 2.0, "renderer": "ray"},
    "clip": {"technique": "ray-depth", "fade_width_mm": 4.0,
             "objects": [{"shape": "sphere", "centre": [0, 0, 0], "radius": 30, "sdf_spacing_mm": 4.0}]}})";
  const auto gl = test::runIncise("render --scene " + scene + " --out " + (dir / "gl.png").string());
  const auto cpu = test::runIncise("render --scene " + scene + " --backend cpu --reference same-representation --out " +
                                   (dir / "cpu.png").string());
  const std::string message = "clip.fade_width_mm / clip.explode_offset_mm: ray-depth clipping peels the clip meshes";
  EXPECT_NE(gl.code, 0);
  EXPECT_NE(cpu.code, 0);
  EXPECT_NE(gl.output.find(message), std::string::npos) << gl.output;
  EXPECT_NE(cpu.output.find(message), std::string::npos) << cpu.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "cpu.png"));
  // Without the fade the same-representation reference draws, and the mode is saved.
  const auto drawn = test::runIncise(
      "render --phantom segmentation --phantom-size 24 --size 24x24 --backend cpu "
      "--reference same-representation --out " +
      (dir / "same.png").string() + " --save-scene " + (dir / "same.json").string());
  ASSERT_EQ(drawn.code, 0) << drawn.output;
  std::stringstream saved;
  saved << std::ifstream(dir / "same.json").rdbuf();
  EXPECT_NE(saved.str().find("\"reference\": \"same-representation\""), std::string::npos) << saved.str();
  const auto bad = test::runIncise("render --phantom segmentation --backend cpu --reference approximate --out " +
                                   (dir / "bad.png").string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--reference"), std::string::npos) << bad.output;
  const auto md = test::runIncise("features --markdown");
  EXPECT_EQ(md.code, 0);
  EXPECT_EQ(md.output, featureMatrixMarkdown());
}

}  // namespace
}  // namespace incise
