// The scene file: round trip, and malformed files named by file and field.
#include <gtest/gtest.h>

#include "app/scene_file.h"
#include "io/error.h"

namespace incise {
namespace {

std::string errorOf(const std::string& json) {
  try {
    parseScene(json, "bad.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SceneFile, RoundTripKeepsEverything) {
  Scene s = defaultScene();
  s.camera.projection = Projection::Orthographic;
  s.shading.enabled = true;
  s.shading.lights.push_back(Light{});
  s.shading.clipSurface = ClipSurfaceModel::Impregnation;
  s.shading.weight = WeightFunction::Smooth;
  s.clip.mode = ClipMode::Probe;
  ClipObject box;
  box.shape = ClipShape::box(glm::dvec3(1, 2, 3), glm::dvec3(4, 5, 6));
  s.clip.objects.push_back(box);
  const std::string text = sceneToJson(s);
  const Scene r = parseScene(text, "x.json");
  EXPECT_EQ(sceneToJson(r), text);
  EXPECT_EQ(r.clip.objects.size(), 2u);
  EXPECT_EQ(r.clip.objects[1].shape->kind, ShapeKind::Box);
  EXPECT_EQ(r.camera.projection, Projection::Orthographic);
  EXPECT_EQ(r.shading.clipSurface, ClipSurfaceModel::Impregnation);
}

TEST(SceneFile, ErrorsNameTheFieldAndWhatWasExpected) {
  EXPECT_EQ(errorOf("{"), errorOf("{"));  // deterministic
  EXPECT_NE(errorOf("{").find("bad.json: json: not valid JSON"), std::string::npos);
  EXPECT_EQ(errorOf("{}"), "bad.json: volume: missing; expected {\"path\": ...} or {\"phantom\": ...}");
  EXPECT_EQ(errorOf(R"({"volume":{"phantom":"fig9"},"camera":{"azimut":3}})"),
            "bad.json: camera.azimut: unknown field (misspelt?)");
  EXPECT_EQ(errorOf(R"({"volume":{"phantom":"fig9"},"render":{"width":-4}})"),
            "bad.json: render.width: expected an integer in [1, 16384], got -4");
  EXPECT_EQ(errorOf(R"({"volume":{"phantom":"fig9"},"render":{"step_mm":"fine"}})"),
            "bad.json: render.step_mm: expected a number, got string");
  EXPECT_EQ(errorOf(R"({"volume":{"phantom":"fig9"},"clip":{"technique":"magic","objects":[]}})"),
            "bad.json: clip.technique: unknown clip technique 'magic'; expected one of: none, analytic, "
            "ray-depth, single-boundary, two-pass, depth-shift, inverse-z, shadow-test, multipass, "
            "voxel-binary, voxel-distance");
  EXPECT_EQ(
      errorOf(
          R"({"volume":{"phantom":"fig9"},"clip":{"technique":"analytic","objects":[{"shape":"sphere","radius":0}]}})"),
      "bad.json: clip.objects[0].radius: expected a value in [1e-06, 1e+06], got 0");
  EXPECT_EQ(errorOf(R"({"volume":{"phantom":"fig9","path":"a.nii"}})"),
            "bad.json: volume: expected exactly one of path or phantom");
  EXPECT_EQ(errorOf(R"({"volume":{"phantom":"fig9"},"camera":{"near":10,"far":5}})"),
            "bad.json: camera.far: expected far > near");
}

}  // namespace
}  // namespace incise

#include <filesystem>
#include <fstream>

namespace incise {
namespace {

TEST(SceneFile, TransferFunctionFiles) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto good = dir / "incise-tf-good.json", bad = dir / "incise-tf-bad.json";
  std::ofstream(good) << R"({"window": 400, "level": 40, "points": [[0, 0, 0, 0, 0], [1, 1, 0.5, 0.2, 0.3]]})";
  std::ofstream(bad) << R"({"window": 400, "points": [[0, 0, 0, 0, 0], [0.5, 2, 0, 0, 0.3]]})";
  const TransferFunction tf = readTransferFunctionFile(good);
  EXPECT_DOUBLE_EQ(tf.window, 400.0);
  EXPECT_EQ(tf.points.size(), 2u);
  EXPECT_NEAR(tf.at(240.0).colour.g, 0.5, 1e-12);  // level + window/2: the last point
  try {
    readTransferFunctionFile(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), bad.string() + ": points[1]: expected colour components in [0,1]");
  }
}

}  // namespace
}  // namespace incise
