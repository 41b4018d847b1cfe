// The command line on CLI11 (issue 10): every command answers --help, takes --opt=value,
// and reports bad values with the option's name, what it expected and exit 2; the name
// tables of the scene enums parse, print and list their choices.
#include <gtest/gtest.h>

#include "app/cli.h"
#include "io/image_write.h"
#include "render/scene.h"
#include "tests/support/cli_support.h"

namespace incise {
namespace {

using test::runIncise;

TEST(CliParser, EveryCommandHasGeneratedHelp) {
  const std::pair<const char*, const char*> commands[] = {
      {"render", "--save-scene"}, {"phantom", "--phantom-size"}, {"info", "--series"}, {"mesh", "--triangles"},
      {"sdf", "--band"},          {"study", "--convergence"},    {"view", "--replay"},
  };
  const bool withViewer = runIncise("--help").output.find("\n  view ") != std::string::npos;  // INCISE_WITH_GLFW
  for (const auto& [name, option] : commands) {
    if (std::string(name) == "view" && !withViewer) continue;
    for (const char* flag : {"--help", "-h"}) {
      const auto r = runIncise(std::string(name) + " " + flag);
      EXPECT_EQ(r.code, 0) << name << " " << flag << "\n" << r.output;
      EXPECT_NE(r.output.find(std::string("Usage: incise ") + name), std::string::npos) << r.output;
      EXPECT_NE(r.output.find(option), std::string::npos) << name << "\n" << r.output;
    }
  }
  const auto top = runIncise("--help");
  EXPECT_EQ(top.code, 0);
  for (const auto& [name, option] : commands) {
    if (std::string(name) == "view" && !withViewer) continue;
    EXPECT_NE(top.output.find(name), std::string::npos) << top.output;
  }
  EXPECT_EQ(runIncise("").code, 2);
}

TEST(CliParser, OptionEqualsValueIsTheSameAsTwoWords) {
  const auto d = test::scratchDir("cli-parser");
  ASSERT_EQ(runIncise("render --size=40x24 --out=" + (d / "a.png").string()).code, 0);
  ASSERT_EQ(runIncise("render --size 40x24 --out " + (d / "b.png").string()).code, 0);
  const ImageRGBA a = readPng(d / "a.png"), b = readPng(d / "b.png");
  EXPECT_EQ(a.width, 40);
  EXPECT_EQ(a.height, 24);
  EXPECT_EQ(a.rgba, b.rgba);
}

TEST(CliParser, BadValuesNameTheOptionAndWhatItExpects) {
  const auto d = test::scratchDir("cli-parser-bad");
  const std::string out = " --out " + (d / "never.png").string();
  struct Case {
    std::string args, firstLine;
  };
  const Case cases[] = {
      {"render" + out + " --step abc", "incise render: --step: expected a number, got 'abc'"},
      {"render" + out + " --step 0", "incise render: --step: expected a value in [0.001, 100], got 0"},
      {"render" + out + " --projection fisheye",
       "incise render: --projection: expected perspective or orthographic, got 'fisheye'"},
      {"render" + out + " --renderer gpu", "incise render: --renderer: expected auto, ray or slice, got 'gpu'"},
      {"render" + out + " --context wayland", "incise render: --context: expected osmesa or egl, got 'wayland'"},
      {"render" + out + " --camera 10",
       "incise render: --camera: expected AZ,EL or AZ,EL,DIST (comma-separated "
       "numbers), got '10'"},
      {"render" + out + " --phantom-size 2.5", "incise render: --phantom-size: expected an integer, got '2.5'"},
      {"render" + out + " --bogus=3", "incise render: unknown option --bogus"},
      {"render a.nii b.nii" + out, "incise render: unexpected argument 'b.nii'"},
      {"render", "incise render: --out is required"},
      {"phantom fig9", "incise phantom: --out is required"},
      {"phantom fig9 --phantom-size -1" + out,
       "incise phantom: --phantom-size: expected an integer in [0, 512], got -1"},
      {"mesh x.nii.gz --label 2 --smooth 2" + out, "incise mesh: --smooth: expected a value in [0, 1], got 2"},
      {"sdf x.nii.gz --label 2 --band -1" + out, "incise sdf: --band: expected a value in [0, 1000], got -1"},
      {"info", "incise info: expected a PATH"},
  };
  for (const Case& c : cases) {
    const auto r = runIncise(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_EQ(r.output.substr(0, r.output.find('\n')), c.firstLine) << c.args;
    // Usage on error: the command's usage line and where to find more.
    EXPECT_NE(r.output.find("Usage: incise "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--help)"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(d / "never.png")) << c.args;
  }
}

TEST(CliParser, PhantomSizeHasOneNameAndTheOldOneStillWorks) {
  const auto d = test::scratchDir("cli-phantom-size");
  auto r = runIncise("phantom fig9 --phantom-size 24 --out " + (d / "new").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("24x24x24 voxels"), std::string::npos) << r.output;
  r = runIncise("phantom fig9 --size 24 --out " + (d / "old").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("24x24x24 voxels"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--size N is now --phantom-size N"), std::string::npos) << r.output;
  r = runIncise("phantom fig9 --size 64x64 --out " + (d / "bad").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("incise phantom: --size: expected an integer, got '64x64'"), std::string::npos) << r.output;
}

template <class E>
void expectRoundTrip() {
  for (const auto& n : EnumNames<E>::table) {
    EXPECT_EQ(enumFromName<E>(n.name), n.value) << n.name;
    EXPECT_STREQ(enumName(n.value), n.name);
  }
}

TEST(EnumNames, EveryEnumParsesWhatItPrints) {
  expectRoundTrip<Projection>();
  expectRoundTrip<ClipMode>();
  expectRoundTrip<ClipCombine>();
  expectRoundTrip<ClipTechnique>();
  expectRoundTrip<ClipSurfaceModel>();
  expectRoundTrip<WeightFunction>();
  expectRoundTrip<SegmentVisibility>();
  expectRoundTrip<RendererChoice>();
  try {
    enumFromName<ClipSurfaceModel>("glass");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown clip-surface model 'glass'; expected one of: none, skin, impregnation, surface");
  }
  EXPECT_EQ(app::orList(app::enumNameList<ClipMode>()), "probe or cut");
}

}  // namespace
}  // namespace incise
