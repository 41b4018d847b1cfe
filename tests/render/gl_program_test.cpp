// Program building: errors mapped to .glsl file and line, includes, hooks, variant
// sources, and every generated variant checked by glslangValidator.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "render/gl/program.h"
#include "render/gl/shader_sources.h"
#include "render/ray/ray_renderer.h"
#include "render/slice/slice_renderer.h"
#include "tests/support/gl_test_env.h"

namespace incise {
namespace {

gl::ShaderLookup mapLookup(const std::map<std::string, std::string>& files) {
  return [files](const std::string& name) -> const char* {
    const auto it = files.find(name);
    return it == files.end() ? nullptr : it->second.c_str();
  };
}

const std::map<std::string, std::string> kTestFiles = {
    {"plain.vert", "void main() {\n  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);\n}\n"},
    {"helper.glsl", "// a helper\nfloat twice(float x) {\n  return 2.0 * x +;\n}\n"},  // error: line 3
    {"good_helper.glsl", "// a helper\nfloat twice(float x) {\n  return 2.0 * x;\n}\n"},
    {"broken.frag",  // error on line 6, after an include of 4 lines
     "#include \"good_helper.glsl\"\nout vec4 c;\nvoid main() {\n  float a = twice(1.0);\n"
     "  c = vec4(a);\n  c = undeclared_thing;\n}\n"},
    {"includes_bad.frag", "out vec4 c;\n#include \"helper.glsl\"\nvoid main() { c = vec4(twice(1.0)); }\n"},
    {"hooked.frag", "out vec4 c;\n// HOOK: colour - defines vec4 colour()\nvoid main() { c = colour(); }\n"},
    {"twice_hooked.frag", "// HOOK: colour - a\n// HOOK: colour - b\nvoid main() {}\n"},
    {"colour.glsl", "vec4 colour() { return vec4(1.0); }\n"},
};

std::string buildError(const std::string& frag, const gl::HookMap& hooks = {}) {
  gl::ProgramDesc d;
  d.vertex = "plain.vert";
  d.fragment = frag;
  d.hooks = hooks;
  d.label = "test";
  try {
    gl::Program::build(d, mapLookup(kTestFiles));
  } catch (const gl::ShaderError& e) {
    return e.what();
  }
  return "";
}

TEST(GlProgram, CompileErrorNamesTheGlslFileAndLine) {
  auto ctx = test::makeTestContext();
  const std::string err = buildError("broken.frag");
  ASSERT_FALSE(err.empty()) << "broken.frag compiled";
  EXPECT_NE(err.find("broken.frag:6"), std::string::npos) << err;
  EXPECT_EQ(err.find("0:"), std::string::npos) << "unmapped source-string numbers left:\n" << err;
}

TEST(GlProgram, ErrorInAnIncludedFileNamesThatFile) {
  auto ctx = test::makeTestContext();
  const std::string err = buildError("includes_bad.frag");
  EXPECT_NE(err.find("helper.glsl:3"), std::string::npos) << err;
}

TEST(GlProgram, HooksAreFilledExactlyOnce) {
  auto ctx = test::makeTestContext();
  EXPECT_EQ(buildError("hooked.frag", {{"colour", "colour.glsl"}}), "");
  EXPECT_NE(buildError("hooked.frag").find("hooked.frag:2: hook 'colour' is not filled"), std::string::npos);
  EXPECT_NE(buildError("hooked.frag", {{"colour", "colour.glsl"}, {"extra", "good_helper.glsl"}}).find("'extra'"),
            std::string::npos);
  EXPECT_NE(buildError("twice_hooked.frag", {{"colour", "colour.glsl"}}).find("appears twice"), std::string::npos);
  EXPECT_NE(buildError("missing.frag").find("no shader file 'missing.frag'"), std::string::npos);
}

TEST(GlProgram, LogMappingHandlesMesaAndGlslangFormats) {
  const std::vector<std::string> files = {"<defines>", "ray/raycast.frag", "ray/clip_analytic.glsl"};
  EXPECT_EQ(gl::mapShaderLog("2:17(5): error: x\n", files), "ray/clip_analytic.glsl:17(5): error: x\n");
  EXPECT_EQ(gl::mapShaderLog("0:200017(5): error: x\n", files), "ray/clip_analytic.glsl:17(5): error: x\n");
  EXPECT_EQ(gl::mapShaderLog("0:3(1): error: y\n", files), "<defines>:3(1): error: y\n");
  EXPECT_EQ(gl::mapShaderLog("ERROR: 1:123: 'y' : undeclared\n", files),
            "ERROR: ray/raycast.frag:123: 'y' : undeclared\n");
}

Scene sceneWith(bool clip, Projection p) {
  Scene s;
  s.camera.projection = p;
  if (clip) {
    s.clip.technique = ClipTechnique::Analytic;
    ClipObject o;
    o.shape = ClipShape::sphere(glm::dvec3(0.0), 10.0);
    s.clip.objects.push_back(o);
  }
  return s;
}

TEST(GlVariants, KeyFollowsTheScene) {
  EXPECT_EQ(variantKeyFor(sceneWith(false, Projection::Perspective)).name(), "base");
  EXPECT_EQ(variantKeyFor(sceneWith(true, Projection::Orthographic)).name(), "ortho+clip+clip-analytic+clip-one-shape");
  Scene shaded = sceneWith(false, Projection::Perspective);
  shaded.shading.enabled = true;
  EXPECT_TRUE(variantKeyFor(shaded).has(Feature::Shading));
  EXPECT_TRUE(RayRenderer::variantFor(shaded).has(Feature::Shading));
  const std::string defs = variantDefines(variantKeyFor(sceneWith(true, Projection::Perspective)));
  EXPECT_NE(defs.find("#define INCISE_CLIP_ANALYTIC 1"), std::string::npos) << defs;
}

// The feature table names every bit once: bits 0..N-1, each with its own name and #define,
// so a new Feature cannot be added without its row (and its predicate) in feature_key.cpp.
TEST(GlVariants, EveryFeatureBitHasOneRow) {
  const auto& all = allFeatures();
  std::set<std::string> names, defines;
  uint32_t seen = 0;
  for (Feature f : all) {
    EXPECT_EQ(seen & uint32_t(f), 0u) << featureName(f) << " listed twice";
    seen |= uint32_t(f);
    names.insert(featureName(f));
    const std::string d = variantDefines(VariantKey{uint32_t(f)});
    defines.insert(d.substr(d.rfind("#define ")));
  }
  EXPECT_EQ(seen, (1u << all.size()) - 1u) << "feature bits are not contiguous";
  EXPECT_EQ(names.size(), all.size());
  EXPECT_EQ(defines.size(), all.size());
  EXPECT_EQ(names.count("?"), 0u);
}

TEST(GlVariants, KeyBitsFollowTheirSceneFields) {
  Scene s = sceneWith(true, Projection::Perspective);
  s.shading.enabled = true;
  s.shading.precomputedGradients = true;
  s.shading.clipSurface = ClipSurfaceModel::Impregnation;
  EXPECT_EQ(variantKeyFor(s).name(), "clip+clip-analytic+shading+gradient-texture+impregnation+clip-one-shape");
  s.clip.technique = ClipTechnique::RayDepth;  // the layer measured along the ray from the peeled boundary
  EXPECT_EQ(variantKeyFor(s).name(), "clip+shading+clip-depth+gradient-texture+impregnation");
  s.clip.technique = ClipTechnique::VoxelBinary;  // a mask has no distance: no layer
  EXPECT_EQ(variantKeyFor(s).name(), "clip+shading+clip-voxel-binary+gradient-texture");
  s.clip.fadeWidthMm = 4.0;
  s.clip.explodeOffsetMm = glm::dvec3(10, 0, 0);
  EXPECT_EQ(variantKeyFor(s).name(), "clip+shading+clip-voxel-binary+gradient-texture+clip-fade+clip-explode");
  EXPECT_EQ(RayRenderer::variantFor(s).name(), "clip+shading+clip-voxel-binary+gradient-texture+clip-explode");
  s.clip.fadeWidthMm = 0.0;
  s.clip.explodeOffsetMm = glm::dvec3(0.0);
  s.shading.clipSurface = ClipSurfaceModel::Surface;
  s.clip.objects.front().shape = ClipShape::torus(glm::dvec3(0.0), 20.0, 5.0);
  s.clip.technique = ClipTechnique::Analytic;
  EXPECT_EQ(variantKeyFor(s).name(), "clip+clip-analytic+shading+clip-torus+gradient-texture+clip-surface");
  s.shading.enabled = false;  // the clip-surface model is part of shading
  SegmentStyle st;
  st.label = 2;
  s.segments = {st};
  s.smoothSegmentBoundaries = true;
  EXPECT_EQ(variantKeyFor(s).name(), "clip+clip-analytic+clip-torus+tagging+smooth-segments");
}

TEST(GlVariants, SceneWithoutClippingCompilesNoClipCode) {
  const auto plain = RayRenderer::sources(RayRenderer::variantFor(sceneWith(false, Projection::Perspective)));
  const auto clipped = RayRenderer::sources(RayRenderer::variantFor(sceneWith(true, Projection::Perspective)));
  for (const char* clipCode : {"clipShapeSpans", "ClipParams", "#define INCISE_CLIP", "ray/clip_analytic.glsl"}) {
    EXPECT_EQ(plain.fragment.find(clipCode), std::string::npos) << clipCode;
    EXPECT_NE(clipped.fragment.find(clipCode), std::string::npos) << clipCode;
  }
  EXPECT_NE(plain.fragment.find("ray/clip_none.glsl"), std::string::npos);
  EXPECT_EQ(plain.fragment.find("#define INCISE_ORTHOGRAPHIC"), std::string::npos);
}

#ifdef INCISE_GLSLANG_VALIDATOR
// Every program either renderer can build, generated from the technique lists: the ray
// caster's variants (RayRenderer::supportedVariants, from the technique registry), the
// slice renderer's variants (from the slice technique list), its clip-surface program and
// the techniques' pass programs. Every embedded shader file must be in one of them.
TEST(GlVariants, EveryVariantPassesGlslangValidator) {
  const std::filesystem::path dir = std::filesystem::path(INCISE_TEST_OUTPUT) / "glslang";
  std::filesystem::create_directories(dir);
  std::vector<std::pair<std::string, gl::ProgramSources>> programs;
  for (const VariantKey key : RayRenderer::supportedVariants()) {
    const auto src = RayRenderer::sources(key);
    gl::ProgramSources p;
    p.vertex.text = src.vertex;
    p.fragment.text = src.fragment;
    programs.emplace_back("ray+" + key.name(), p);
    const auto bricked = RayRenderer::sources(key, true, true);  // the same variant over bricks (INCISE_BRICKS)
    p.vertex.text = bricked.vertex;
    p.fragment.text = bricked.fragment;
    programs.emplace_back("ray-bricks+" + key.name(), p);
  }
  for (const SliceVariant& v : SliceRenderer::supportedVariants())
    programs.emplace_back(v.name(), SliceRenderer::sources(v));
  const VariantKey surfaceKey = VariantKey{}.with(Feature::Shading).with(Feature::ClipSurface);
  programs.emplace_back("slice-clip-surface", gl::composeProgram(SliceRenderer::surfaceProgramDesc(surfaceKey)));
  programs.emplace_back("slice-clip-surface-faces",
                        gl::composeProgram(SliceRenderer::surfaceProgramDesc(surfaceKey, true)));
  programs.emplace_back("slice-clip-surface-tagged",
                        gl::composeProgram(SliceRenderer::surfaceProgramDesc(surfaceKey.with(Feature::Tagging), true)));
  programs.emplace_back("slice-clip-surface-in-sweep",
                        gl::composeProgram(SliceRenderer::sweepSurfaceProgramDesc(surfaceKey)));
  for (const gl::ProgramDesc& d : slicePassPrograms()) programs.emplace_back("pass+" + d.label, gl::composeProgram(d));
  EXPECT_GT(programs.size(), 40u);
  // Issue 11: the list once held 19 hand-picked ray variants and no slice program. Both
  // renderers' programs are generated now; the slice ones (variants, surface layer, passes)
  // must be among them, and every embedded shader file is checked to be in one (below).
  size_t slicePrograms = 0;
  for (const auto& p : programs) slicePrograms += p.first.rfind("slice", 0) == 0 || p.first.rfind("pass+", 0) == 0;
  std::printf("[ measure  ] glslangValidator: %zu programs, %zu of the slice renderer\n", programs.size(),
              slicePrograms);
  EXPECT_GT(slicePrograms, SliceRenderer::supportedVariants().size());
  std::set<std::string> used;
  // Many programs share a stage's text (every ray variant has the same vertex shader); each
  // distinct text is validated once (one glslangValidator process each).
  std::set<std::string> validated;
  int n = 0;
  for (const auto& [name, src] : programs) {
    ++n;
    for (const auto& [ext, text] : {std::pair{"vert", src.vertex.text}, std::pair{"frag", src.fragment.text}}) {
      if (!validated.insert(std::string(ext) + "\n" + text).second) continue;
      const auto file = dir / (std::to_string(n) + "." + ext);
      std::ofstream(file) << text;
      const auto log = dir / (std::to_string(n) + "." + ext + ".log");
      const std::string cmd =
          std::string(INCISE_GLSLANG_VALIDATOR) + " \"" + file.string() + "\" > \"" + log.string() + "\" 2>&1";
      const int rc = std::system(cmd.c_str());
      std::ifstream in(log);
      std::stringstream out;
      out << in.rdbuf();
      EXPECT_EQ(rc, 0) << name << "." << ext << " (" << file << "):\n" << out.str();
      for (const auto& s : gl::embeddedShaders())
        if (text.find(std::string("  // ") + s.name + "\n") != std::string::npos) used.insert(s.name);
    }
  }
  for (const auto& s : gl::embeddedShaders())
    EXPECT_TRUE(used.count(s.name)) << s.name << " is in no validated program";
  std::printf("[ measure  ] glslangValidator: %zu distinct shader texts\n", validated.size());
}
#else
TEST(GlVariants, EveryVariantPassesGlslangValidator) { GTEST_SKIP() << "glslangValidator not found at configure time"; }
#endif

TEST(GlVariants, EveryVariantCompilesOnTheDriver) {
  auto ctx = test::makeTestContext();
  for (const VariantKey key : RayRenderer::supportedVariants()) {
    const auto src = RayRenderer::sources(key);
    EXPECT_FALSE(src.fragment.empty());
  }
  // Compiled through the renderer: one program per variant key, reused.
  const VolumeData data = test::phantomData("fig9", 8);
  RayRenderer r;
  for (bool clip : {false, true})
    for (Projection p : {Projection::Perspective, Projection::Orthographic}) {
      Scene s = sceneWith(clip, p);
      s.render.width = s.render.height = 8;
      s.camera = Camera::framing(data.grid.centre(), data.grid.diagonal());
      s.camera.projection = p;
      EXPECT_NO_THROW(r.render(s, data)) << variantKeyFor(s).name();
      EXPECT_NO_THROW(r.render(s, data));
    }
  EXPECT_EQ(r.cachedPrograms(), 4);
}

}  // namespace
}  // namespace incise
