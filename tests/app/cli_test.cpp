// The `incise` command as a user runs it: the README's first command, and bad input
// answered with a clear message, a non-zero exit and no partial output file.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "io/image_write.h"
#include "tests/support/image_compare.h"

namespace incise {
namespace {

namespace fs = std::filesystem;

struct CommandResult {
  int code;
  std::string output;  // stdout and stderr
};

CommandResult incise(const std::string& args) {
  const std::string cmd = std::string(INCISE_EXE) + " " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe.get())) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe.release());
  return {WEXITSTATUS(status), out};
}

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("incise-cli-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(Cli, DefaultSceneRendersANonUniformPng) {
  const fs::path out = tempDir() / "default.png";
  const CommandResult r = incise("render --out " + out.string() + " --size 128x128");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("wrote " + fs::absolute(out).lexically_normal().string()), std::string::npos) << r.output;
  const ImageRGBA img = readPng(out);
  ASSERT_EQ(img.width, 128);
  double lo = 1, hi = 0;
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    lo = std::min(lo, double(img.rgba[i]));
    hi = std::max(hi, double(img.rgba[i]));
  }
  EXPECT_GT(hi - lo, 0.3);
  test::keepArtifact("cli-default-scene", img);
}

TEST(Cli, SavedSceneReproducesTheImageExactly) {
  const fs::path d = tempDir();
  ASSERT_EQ(incise("render --phantom segmentation --phantom-size 40 --tf ct-soft-tissue --size 48x40 --camera 20,10 "
                   "--out " +
                   (d / "a.png").string() + " --save-scene " + (d / "a.json").string())
                .code,
            0);
  const CommandResult r = incise("render --scene " + (d / "a.json").string() + " --out " + (d / "b.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const ImageRGBA a = readPng(d / "a.png"), b = readPng(d / "b.png");
  EXPECT_EQ(a.rgba, b.rgba);
}

TEST(Cli, CpuAndGlBackendsAgreeOnTheDefaultScene) {
  const fs::path d = tempDir();
  ASSERT_EQ(incise("render --size 64x64 --backend gl --out " + (d / "gl.png").string()).code, 0);
  ASSERT_EQ(incise("render --size 64x64 --backend cpu --out " + (d / "cpu.png").string()).code, 0);
  const auto e = test::compareImages(readPng(d / "gl.png"), readPng(d / "cpu.png"), 0.1);
  EXPECT_LT(e.rmse, 0.01);  // the reference uses dx/4: quadrature difference only
}

TEST(Cli, BadInputIsNamedAndLeavesNoOutput) {
  const fs::path d = tempDir();
  const fs::path out = d / "never.png";
  struct Case {
    std::string args, expected;
    int code;
  };
  std::ofstream(d / "bad.json") << R"({"volume": {"phantom": "fig9"}, "render": {"width": 0}})";
  std::ofstream(d / "garbage.nii") << "this is not a NIfTI file";
  const Case cases[] = {
      {"render --out " + out.string() + " --size 0x10", "--size: expected WxH with sizes in [1, 16384], got '0x10'", 2},
      {"render --out " + out.string() + " --size 99999x99999", "--size: expected WxH", 2},
      {"render --phantom nosuch --out " + out.string(), "unknown phantom 'nosuch'", 1},
      {"render --scene " + (d / "bad.json").string() + " --out " + out.string(),
       (d / "bad.json").string() + ": render.width: expected an integer in [1, 16384], got 0", 1},
      {"render " + (d / "missing.nii.gz").string() + " --out " + out.string(), "missing.nii.gz", 1},
      {"render " + (d / "garbage.nii").string() + " --out " + out.string(), "garbage.nii", 1},
      {"render --out " + out.string() + " --tf nosuch", "unknown transfer-function preset 'nosuch'", 2},
      {"render --out " + out.string() + " --backend vulkan", "--backend: expected gl or cpu", 2},
      {"render --bogus", "unknown option --bogus", 2},
      {"frobnicate", "unknown command 'frobnicate'", 2},
  };
  for (const Case& c : cases) {
    const CommandResult r = incise(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // No temporary file left behind either.
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Cli, PhantomCommandWritesVolumeAndLabels) {
  const fs::path d = tempDir() / "phantoms";
  const CommandResult r = incise("phantom segmentation --size 32 --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "segmentation.nii.gz"));
  EXPECT_TRUE(fs::exists(d / "segmentation_labels.nii.gz"));
  const CommandResult info = incise("info " + (d / "segmentation_labels.nii.gz").string());
  ASSERT_EQ(info.code, 0) << info.output;
  EXPECT_NE(info.output.find("liver"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("nodule"), std::string::npos) << info.output;
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

TEST(Cli, MeshAndSdfCommandsOnAPhantomLabelMap) {
  const fs::path d = tempDir() / "geometry";
  ASSERT_EQ(incise("phantom segmentation --size 32 --out " + d.string()).code, 0);
  const std::string labels = (d / "segmentation_labels.nii.gz").string();
  CommandResult r = incise("mesh " + labels + " --label 2 --no-cache --out " + (d / "liver.stl").string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = incise("info " + (d / "liver.stl").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("closed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("oriented outward"), std::string::npos) << r.output;
  r = incise("sdf " + labels + " --label 2 --no-cache --spacing 4 --out " + (d / "liver_sdf.nii.gz").string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = incise("sdf --mesh " + (d / "liver.stl").string() + " --no-cache --spacing 4 --out " +
             (d / "mesh_sdf.nii.gz").string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = incise("info " + (d / "liver_sdf.nii.gz").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("float32"), std::string::npos) << r.output;
  // A label that is not there: named, no file written.
  r = incise("mesh " + labels + " --label 77 --no-cache --out " + (d / "none.stl").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("77"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "none.stl"));
  r = incise("sdf " + labels + " --label 2 --out " + (d / "x.png").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("must end in .nii or .nii.gz"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace incise

namespace incise {
namespace {

TEST(Cli, ReopeningACaseTakesTheSegmentMeshFromTheCache) {
  const fs::path d = tempDir() / "cache-case";
  fs::remove_all(d);
  ASSERT_EQ(incise("phantom segmentation --size 32 --out " + d.string()).code, 0);
  std::ofstream(d / "scene.json")
      << R"({"volume": {"path": "segmentation.nii.gz", "labels": "segmentation_labels.nii.gz"},
    "render": {"width": 32, "height": 32, "step_mm": 2},
    "clip": {"technique": "ray-depth", "objects": [{"labels": [2]}]}})";
  const std::string args = "render --scene " + (d / "scene.json").string() + " --cache " + (d / "cache").string() +
                           " --out " + (d / "a.png").string();
  const CommandResult first = incise(args), second = incise(args);
  ASSERT_EQ(first.code, 0) << first.output;
  ASSERT_EQ(second.code, 0) << second.output;
  EXPECT_EQ(first.output.find("from the cache"), std::string::npos) << first.output;
  EXPECT_NE(second.output.find("segment mesh from the cache"), std::string::npos) << second.output;
}

}  // namespace
}  // namespace incise
