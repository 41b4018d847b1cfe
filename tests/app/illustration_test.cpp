// Output for illustrators (issue 15), end to end through the `incise` binary on small
// phantoms: transparent background (alpha and premultiplication checked against opaque
// renders over black and white), 16-bit PNG, supersampling (edge error against an 8 x 8
// render, measured), clip options on the command line (their effect, the saved scene, a
// bit-identical re-render), --frame visible, views and turntable with a contact sheet,
// segment colours from the label table and the legend; bad option values named exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "app/legend.h"
#include "app/scene_data.h"
#include "app/scene_file.h"
#include "io/image_write.h"
#include "io/load.h"
#include "io/mesh_files.h"
#include "segmentation/clip_shapes.h"
#include "tests/support/cli_support.h"

namespace incise {
namespace {

namespace fs = std::filesystem;
using test::runIncise;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A small lit segmentation phantom, written once per test program.
struct Case {
  fs::path dir, volume, labels;
};
const Case& phantom() {
  static const Case c = [] {
    Case k;
    k.dir = test::scratchDir("illustration");
    const auto r = runIncise("phantom segmentation --phantom-size 40 --out " + k.dir.string());
    EXPECT_EQ(r.code, 0) << r.output;
    k.volume = k.dir / "segmentation.nii.gz";
    k.labels = k.dir / "segmentation_labels.nii.gz";
    return k;
  }();
  return c;
}

std::string base(const std::string& size = "48x48") {
  return "render " + phantom().volume.string() + " --labels " + phantom().labels.string() +
         " --tf ct-soft-tissue --step 1 --no-cache --size " + size + " ";
}

double rmse(const ImageRGBA& a, const ImageRGBA& b, int channels = 3) {
  double s = 0;
  size_t n = 0;
  for (size_t p = 0; p < a.rgba.size(); p += 4)
    for (int c = 0; c < channels; ++c, ++n) s += std::pow(double(a.rgba[p + c]) - b.rgba[p + c], 2);
  return std::sqrt(s / double(n));
}

TEST(Illustration, TransparentBackgroundIsStraightAlphaOfTheCoverage) {
  const fs::path d = test::scratchDir("illustration-alpha");
  const std::string cam = "--camera 30,20 ";
  ASSERT_EQ(runIncise(base() + cam + "--background transparent --out " + (d / "t.png").string()).code, 0);
  ASSERT_EQ(runIncise(base() + cam + "--background 0,0,0 --out " + (d / "k.png").string()).code, 0);
  ASSERT_EQ(runIncise(base() + cam + "--background 1,1,1 --out " + (d / "w.png").string()).code, 0);
  const ImageRGBA t = readPng(d / "t.png"), k = readPng(d / "k.png"), w = readPng(d / "w.png");
  // Where the volume is empty (the air around the body, the image corners): alpha 0.
  EXPECT_EQ(t.at(0, 0)[3], 0.0f);
  EXPECT_EQ(t.at(47, 47)[3], 0.0f);
  EXPECT_GT(t.at(24, 24)[3], 0.9f);  // the body
  // Straight alpha: colour * alpha over black and over white gives the opaque renders.
  double maxBlack = 0, maxWhite = 0;
  long partial = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x) {
      const float a = t.at(x, y)[3];
      if (a > 0.02f && a < 0.98f) ++partial;
      for (int c = 0; c < 3; ++c) {
        maxBlack = std::max(maxBlack, double(std::abs(t.at(x, y)[c] * a - k.at(x, y)[c])));
        maxWhite = std::max(maxWhite, double(std::abs(t.at(x, y)[c] * a + (1 - a) - w.at(x, y)[c])));
      }
    }
  std::printf("transparent: %ld partly covered pixels, max error over black %.4f, over white %.4f\n", partial, maxBlack,
              maxWhite);
  EXPECT_LT(maxBlack, 2.5 / 255);  // two 8-bit quantizations
  EXPECT_LT(maxWhite, 2.5 / 255);
}

TEST(Illustration, SixteenBitPngReadsBackWithFinerLevels) {
  const fs::path d = test::scratchDir("illustration-16");
  ASSERT_EQ(runIncise(base() + "--bit-depth 16 --out " + (d / "16.png").string()).code, 0);
  ASSERT_EQ(runIncise(base() + "--out " + (d / "8.png").string()).code, 0);
  int depth16 = 0, depth8 = 0;
  const ImageRGBA a = readPng(d / "16.png", &depth16), b = readPng(d / "8.png", &depth8);
  EXPECT_EQ(depth16, 16);
  EXPECT_EQ(depth8, 8);
  EXPECT_LE(rmse(a, b), 0.5 / 255 + 1e-6);
  long finer = 0;  // values an 8-bit file cannot hold
  for (float v : a.rgba) finer += std::abs(v * 255.0f - std::round(v * 255.0f)) > 0.01f;
  EXPECT_GT(finer, 100);
}

TEST(Illustration, SupersamplingSmoothsTheCutEdge) {
  const fs::path d = test::scratchDir("illustration-ss");
  // A sphere cut into the body: a hard edge across the image.
  const std::string scene = base("40x40") + "--camera 20,10 --clip-sphere 8,-12,6,14 ";
  double err[3];
  const int samples[] = {1, 2, 4};
  ASSERT_EQ(runIncise(scene + "--samples 8 --out " + (d / "ref.png").string()).code, 0);
  const ImageRGBA ref = readPng(d / "ref.png");
  for (int i = 0; i < 3; ++i) {
    const fs::path p = d / ("s" + std::to_string(samples[i]) + ".png");
    const auto run = runIncise(scene + "--samples " + std::to_string(samples[i]) + " --out " + p.string());
    ASSERT_EQ(run.code, 0) << run.output;
    const ImageRGBA img = readPng(p);
    ASSERT_EQ(img.width, 40);
    err[i] = rmse(img, ref);
  }
  std::printf("supersampling: RMSE against 8x8 samples: 1 sample %.4f, 2x2 %.4f, 4x4 %.4f\n", err[0], err[1], err[2]);
  EXPECT_LT(err[1], 0.75 * err[0]);
  EXPECT_LT(err[2], 0.5 * err[0]);
}

TEST(Illustration, ClipOptionsCutWhereTheySayAndAreSavedInTheScene) {
  const fs::path d = test::scratchDir("illustration-clip");
  // Seen from the front (+x is image right), the plane x = c with normal +x: a cut
  // removes x < c, the image's left half.
  const Grid g = loadVolume(phantom().volume).grid();
  const glm::dvec3 c = g.centre();
  const std::string plane = std::to_string(c.x) + "," + std::to_string(c.y) + "," + std::to_string(c.z) + ",1,0,0";
  const fs::path a = d / "a.png", b = d / "b.png", sc = d / "a.json";
  auto r = runIncise(base() + "--camera 0,0 --clip-plane " + plane + " --samples 2 --background transparent " +
                     "--bit-depth 16 --out " + a.string() + " --save-scene " + sc.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const ImageRGBA img = readPng(a);
  double left = 0, right = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 20; ++x) {
      left += img.at(x, y)[3];
      right += img.at(47 - x, y)[3];
    }
  EXPECT_LT(left, 0.5);
  EXPECT_GT(right, 200.0);
  const std::string json = slurp(sc);
  for (const char* field : {"\"shape\": \"half-space\"", "\"technique\": \"analytic\"", "\"mode\": \"cut\"",
                            "\"transparent_background\": true", "\"bit_depth\": 16", "\"samples\": 2"})
    EXPECT_NE(json.find(field), std::string::npos) << field << "\n" << json;
  r = runIncise("render --scene " + sc.string() + " --no-cache --out " + b.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(slurp(a), slurp(b)) << "the saved scene re-renders bit for bit";

  // Segments cut away by depth peeling of their mesh, a probe sphere, the clip surface.
  const fs::path s2 = d / "labels.json";
  r = runIncise(base() + "--cut-labels 2,4 --clip-surface skin --out " + (d / "c.png").string() + " --save-scene " +
                s2.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::string j2 = slurp(s2);
  j2.erase(std::remove_if(j2.begin(), j2.end(), [](char ch) { return ch == ' ' || ch == '\n'; }), j2.end());
  for (const char* field :
       {"\"labels\":[2,4]", "\"technique\":\"ray-depth\"", "\"clip_surface\":\"skin\"", "\"enabled\":true"})
    EXPECT_NE(j2.find(field), std::string::npos) << field << "\n" << j2;
  r = runIncise("render --scene " + s2.string() + " --no-cache --out " + (d / "d.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(slurp(d / "c.png"), slurp(d / "d.png"));

  const fs::path s3 = d / "probe.json";
  r = runIncise(base() + "--clip-sphere 0,0,0,10 --clip-mode probe --technique voxel-distance --out " +
                (d / "e.png").string() + " --save-scene " + s3.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string j3 = slurp(s3);
  EXPECT_NE(j3.find("\"mode\": \"probe\""), std::string::npos) << j3;
  EXPECT_NE(j3.find("\"technique\": \"voxel-distance\""), std::string::npos) << j3;
  EXPECT_NE(j3.find("\"shape\": \"sphere\""), std::string::npos) << j3;
}

TEST(Illustration, FrameVisibleFillsTheImageWithWhatTheClipKeeps) {
  const fs::path d = test::scratchDir("illustration-frame");
  const Grid g = loadVolume(phantom().volume).grid();
  const glm::dvec3 c = g.centre() + glm::dvec3(6, -6, 4);
  const std::string sphere = std::to_string(c.x) + "," + std::to_string(c.y) + "," + std::to_string(c.z) + ",7";
  // A fairly opaque everywhere transfer function: the probe's sphere is the silhouette.
  std::ofstream(d / "tf.json")
      << R"({"window": 100000, "level": 0, "points": [[0, 0.9, 0.8, 0.7, 0.3], [1, 0.9, 0.8, 0.7, 0.3]]})";
  auto fill = [&](const std::string& frame) {
    const fs::path p = d / (frame + ".png");
    const auto r = runIncise("render " + phantom().volume.string() + " --step 1 --size 48x48 --tf " +
                             (d / "tf.json").string() + " --clip-sphere " + sphere +
                             " --clip-mode probe --background transparent --frame " + frame + " --out " + p.string());
    EXPECT_EQ(r.code, 0) << r.output;
    const ImageRGBA img = readPng(p);
    int x0 = 99, x1 = -1, y0 = 99, y1 = -1;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x)
        if (img.at(x, y)[3] > 0.05f)
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    EXPECT_GE(x1, 0) << frame;
    EXPECT_NEAR(0.5 * (x0 + x1), 23.5, 4.0) << frame;  // centred
    EXPECT_NEAR(0.5 * (y0 + y1), 23.5, 4.0) << frame;
    return std::max(x1 - x0 + 1, y1 - y0 + 1) / 48.0;
  };
  const double volumeFill = fill("volume"), visibleFill = fill("visible");
  std::printf("probe sphere: fills %.2f of the image framed on the volume, %.2f framed on the visible part\n",
              volumeFill, visibleFill);
  EXPECT_GT(visibleFill, 1.6 * volumeFill);
  EXPECT_GT(visibleFill, 0.5);  // a sphere inside its framed bounding box (the box's projection is larger)
}

// A mesh file as the clip object (a scene file's clip.objects[].mesh): --frame visible frames
// what its exact inside keeps. Before, mesh files were answered conservatively (never
// shrinking the bounds), so a bunny probing a chest was drawn at the size of the chest.
TEST(Illustration, FrameVisibleFramesWhatAMeshFileKeeps) {
  const fs::path d = test::scratchDir("illustration-frame-mesh");
  const Grid g = loadVolume(phantom().volume).grid();
  const glm::dvec3 c = g.centre() + glm::dvec3(6, -6, 4);
  writeMeshFile(d / "ball.obj", ClipShape::sphere(c, 7.0).mesh(24));
  std::ofstream(d / "tf.json")
      << R"({"window": 100000, "level": 0, "points": [[0, 0.9, 0.8, 0.7, 0.3], [1, 0.9, 0.8, 0.7, 0.3]]})";
  std::ofstream(d / "scene.json") << R"({"volume": {"path": ")" << phantom().volume.string()
                                  << R"("}, "clip": {"technique": "ray-depth", "mode": "probe", "objects": [{"mesh": ")"
                                  << (d / "ball.obj").string() << R"("}]}})";
  auto fill = [&](const std::string& frame) {
    const fs::path p = d / (frame + ".png");
    const auto r =
        runIncise("render --scene " + (d / "scene.json").string() + " --step 1 --size 48x48 --tf " +
                  (d / "tf.json").string() + " --background transparent --frame " + frame + " --out " + p.string());
    EXPECT_EQ(r.code, 0) << r.output;
    const ImageRGBA img = readPng(p);
    int x0 = 99, x1 = -1, y0 = 99, y1 = -1;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x)
        if (img.at(x, y)[3] > 0.05f)
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    EXPECT_GE(x1, 0) << frame;
    EXPECT_NEAR(0.5 * (x0 + x1), 23.5, 4.0) << frame;  // centred
    EXPECT_NEAR(0.5 * (y0 + y1), 23.5, 4.0) << frame;
    return std::max(x1 - x0 + 1, y1 - y0 + 1) / 48.0;
  };
  const double volumeFill = fill("volume"), visibleFill = fill("visible");
  std::printf("probe by a mesh file: fills %.2f of the image framed on the volume, %.2f on the visible part\n",
              volumeFill, visibleFill);
  EXPECT_GT(visibleFill, 1.6 * volumeFill);
  EXPECT_GT(visibleFill, 0.5);
}

TEST(Illustration, ViewsAndTurntableWriteNumberedFramesAndAContactSheet) {
  const fs::path d = test::scratchDir("illustration-views");
  auto r = runIncise(base("32x24") + "--views \"0,0;90,0;45,60\" --out " + (d / "v.png").string() + " --save-scene " +
                     (d / "v.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"v_000.png", "v_001.png", "v_002.png", "v_000.json", "v_002.json"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  EXPECT_FALSE(fs::exists(d / "v.png"));
  EXPECT_NE(slurp(d / "v_002.json").find("\"elevation\": 60.0"), std::string::npos);
  const ImageRGBA sheet = readPng(d / "v_sheet.png");
  EXPECT_EQ(sheet.width, 2 * 32 + 3 * 8);   // 2 x 2 grid for 3 views, 8 px gaps
  EXPECT_GT(sheet.height, 2 * 24 + 3 * 8);  // plus captions
  // Each tile is its frame (opaque frames: copied as they are).
  const ImageRGBA f1 = readPng(d / "v_001.png");
  double e = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x)
      for (int c = 0; c < 3; ++c)
        e = std::max(e, double(std::abs(sheet.at(8 + 32 + 8 + x, 8 + y)[c] - f1.at(x, y)[c])));
  EXPECT_LT(e, 1.0 / 255 + 1e-6);
  r = runIncise(base("24x24") + "--turntable 5 --out " + (d / "t.png").string() + " --save-scene " +
                (d / "t.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "t_004.png"));
  EXPECT_TRUE(fs::exists(d / "t_sheet.png"));
  // From the framed camera's azimuth (30), 72 degrees apart.
  EXPECT_NE(slurp(d / "t_001.json").find("\"azimuth\": 102.0"), std::string::npos) << slurp(d / "t_001.json");
}

TEST(Illustration, SegmentsTakeTheirLabelTableColourAndTheLegendShowsThem) {
  const fs::path d = test::scratchDir("illustration-legend");
  std::ofstream(d / "scene.json") << R"({"volume": {"path": ")" << phantom().volume.string() << R"(", "labels": ")"
                                  << phantom().labels.string() << R"("},
    "render": {"width": 32, "height": 32, "step_mm": 2},
    "segments": [{"label": 2}, {"label": 3, "visibility": "ghosted"}, {"label": 6, "colour": [0, 0, 1]}]})";
  const auto r = runIncise("render --scene " + (d / "scene.json").string() + " --out " + (d / "a.png").string() +
                           " --save-scene " + (d / "used.json").string() + " --legend " + (d / "legend.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("segments 2, 3: coloured from the label table"), std::string::npos) << r.output;
  const LabelMap lm = loadLabelMap(phantom().labels);
  const auto liver = lm.table.at(2).rgb;
  const Scene used = readSceneFile(d / "used.json");
  ASSERT_EQ(used.segments.size(), 3u);
  ASSERT_TRUE(used.segments[0].colour.has_value());
  EXPECT_EQ(*used.segments[0].colour, glm::dvec3(liver[0], liver[1], liver[2]) / 255.0);
  EXPECT_EQ(*used.segments[2].colour, glm::dvec3(0, 0, 1));  // given: kept
  // The legend: one swatch per styled segment in its colour, and the names drawn beside them.
  const ImageRGBA legend = readPng(d / "legend.png");
  auto hasColour = [&](glm::dvec3 c) {
    for (size_t p = 0; p < legend.rgba.size(); p += 4)
      if (std::abs(legend.rgba[p] - c.r) < 0.003 && std::abs(legend.rgba[p + 1] - c.g) < 0.003 &&
          std::abs(legend.rgba[p + 2] - c.b) < 0.003)
        return true;
    return false;
  };
  EXPECT_TRUE(hasColour(glm::dvec3(liver[0], liver[1], liver[2]) / 255.0));
  EXPECT_TRUE(hasColour(glm::dvec3(0, 0, 1)));
  long dark = 0;  // text pixels
  for (size_t p = 0; p < legend.rgba.size(); p += 4) dark += legend.rgba[p] < 0.3f && legend.rgba[p + 2] < 0.3f;
  EXPECT_GT(dark, 50);
  const std::vector<app::LegendEntry> entries = [&] {
    Scene s;
    s.segments = {SegmentStyle{2}, SegmentStyle{3, SegmentVisibility::Ghosted}};
    s.volume.path = phantom().volume.string();
    s.volume.labelsPath = phantom().labels.string();
    s.tfSet = true;
    const LoadedScene loaded = loadSceneData(s);
    return app::legendEntries(s, loaded.data);
  }();
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].name, lm.nameOf(2));
  EXPECT_EQ(entries[1].name, lm.nameOf(3) + " (ghosted)");
}

// --legend on a scene that styles no segment (a command line with --cut-labels): before, the
// image kept the transfer function's colours while the legend showed the label table's, and
// listed the body that --cut-labels 1 had cut away as if it were drawn. Now the segments drawn
// are styled in their table colours and the cut one is left out.
TEST(Illustration, TheLegendOfAnUnstyledSceneMatchesTheImage) {
  const fs::path d = test::scratchDir("illustration-legend-unstyled");
  const auto r = runIncise(base("32x32") + "--cut-labels 1 --out " + (d / "a.png").string() + " --save-scene " +
                           (d / "used.json").string() + " --legend " + (d / "legend.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("--legend: no segment was styled, so the 5 segments drawn are in their label-table "
                          "colours, the colours the legend shows (1 more are clipped away and not listed)"),
            std::string::npos)
      << r.output;
  const LabelMap lm = loadLabelMap(phantom().labels);
  Scene used = readSceneFile(d / "used.json");
  ASSERT_EQ(used.segments.size(), 5u);  // labels 2 .. 6; the body is cut away
  for (const auto& st : used.segments) {
    EXPECT_NE(st.label, 1);
    ASSERT_TRUE(st.colour.has_value()) << st.label;
    const auto rgb = lm.table.at(st.label).rgb;
    EXPECT_EQ(*st.colour, glm::dvec3(rgb[0], rgb[1], rgb[2]) / 255.0) << st.label;
  }
  // Drawn in them: the styled render differs from the transfer function's.
  ASSERT_EQ(runIncise(base("32x32") + "--cut-labels 1 --out " + (d / "tf.png").string()).code, 0);
  EXPECT_GT(rmse(readPng(d / "a.png"), readPng(d / "tf.png")), 0.02);
  // A styled segment that the clip removes says so: cut away, or not among the probed.
  used.segments.insert(used.segments.begin(), SegmentStyle{1});
  const LoadedScene loaded = loadSceneData(used);
  const auto entries = app::legendEntries(used, loaded.data);
  ASSERT_EQ(entries.size(), 6u);
  EXPECT_EQ(entries[0].name, lm.nameOf(1) + " (cut away)");
  EXPECT_EQ(entries[1].name, lm.nameOf(2));
  Scene probe = used;
  probe.clip.mode = ClipMode::Probe;
  const auto probed = app::legendEntries(probe, loaded.data);
  EXPECT_EQ(probed[0].name, lm.nameOf(1));
  EXPECT_EQ(probed[1].name, lm.nameOf(2) + " (clipped away)");
}

TEST(Illustration, BadOutputAndClipValuesAreNamedExactly) {
  const fs::path d = test::scratchDir("illustration-bad");
  const std::string out = " --out " + (d / "never.png").string();
  const std::string vol = "render " + phantom().volume.string() + out;
  const std::pair<std::string, std::string> cases[] = {
      {vol + " --clip-sphere 1,2,3", "--clip-sphere: expected X,Y,Z,R (comma-separated numbers), got '1,2,3'"},
      {vol + " --clip-sphere 0,0,0,-5", "--clip-sphere: expected a radius > 0, got '0,0,0,-5'"},
      {vol + " --clip-plane 0,0,0,0,0,0", "--clip-plane: expected a non-zero normal, got '0,0,0,0,0,0'"},
      {vol + " --clip-box 0,0,0,1,1", "--clip-box: expected X,Y,Z,HX,HY,HZ (comma-separated numbers), got '0,0,0,1,1'"},
      {vol + " --cut-labels 0", "--cut-labels: expected label numbers N[,M...] (positive integers), got '0'"},
      {vol + " --cut-labels 1 --probe-labels 2",
       "--cut-labels and --probe-labels: give one of them (a clip is either a cut or a probe)"},
      {vol + " --cut-labels 1 --clip-mode probe", "--clip-mode probe contradicts --cut-labels"},
      {vol + " --technique magic",
       "--technique: expected none, analytic, ray-depth, single-boundary, two-pass, depth-shift, inverse-z, "
       "shadow-test, multipass, voxel-binary or voxel-distance, got 'magic'"},
      {vol + " --technique analytic",
       "--technique analytic: no clip object (give --cut-labels, --probe-labels or a --clip-* shape, or a scene "
       "file's)"},
      {vol + " --clip-surface glass", "--clip-surface: expected none, skin, impregnation or surface, got 'glass'"},
      {vol + " --bit-depth 12", "--bit-depth: expected 8 or 16, got '12'"},
      {vol + " --samples 9", "--samples: expected an integer in [1, 8], got 9"},
      {vol + " --samples 8 --size 4096x4096",
       "--samples: 8 x 4096 pixels is more than 16384 a side; lower --samples or --size"},
      {vol + " --background 2,0,0", "--background: expected R,G,B in [0, 1] or transparent, got '2,0,0'"},
      {vol + " --background clear",
       "--background: expected R,G,B or transparent (comma-separated numbers), got 'clear'"},
      {vol + " --frame all", "--frame: expected volume, content or visible, got 'all'"},
      {vol + " --views 10", "--views: expected AZ,EL;AZ,EL... (degrees, elevation in [-90, 90]), got '10'"},
      {vol + " --views 0,0 --turntable 4", "--views and --turntable: give one of them"},
      {vol + " --turntable 0", "--turntable: expected an integer in [1, 360], got 0"},
      {vol + " --tf ct-bone --tf ct-angio", "--tf: given more than once"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = runIncise(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_EQ(r.output.substr(0, r.output.find('\n')), "incise render: " + message) << args;
    EXPECT_FALSE(fs::exists(d / "never.png")) << args;
  }
}

}  // namespace
}  // namespace incise
