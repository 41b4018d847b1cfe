// incise study: what accuracy costs in time on a scene (issue 16), a CLI11 command like
// the others (app/commands.h), registered from app/main.cpp because incise_study is
// linked only into the executable.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/cli.h"
#include "app/scene_data.h"
#include "app/scene_file.h"
#include "app/study/study.h"
#include "io/error.h"
#include "segmentation/geometry_cache.h"

namespace incise::app {

namespace {

// What a study run was asked for (the options of `incise study`).
struct StudyArgs {
  std::string scene, suite, out, size, context = "osmesa", cache;
  double targetError = -1.0, budgetMs = -1.0;
  int frames = 0;
  bool quick = false, convergence = false, noCache = false;
};

// The built-in phantom scenes: convex (sphere), concave (torus) and segment clipping.
std::vector<std::pair<std::string, Scene>> phantomSuite() {
  std::vector<std::pair<std::string, Scene>> out;
  {
    Scene s;
    s.volume.phantom = "fig9";
    s.volume.phantomSize = 64;
    s.tf = TransferFunction::preset("fig9");
    s.tfSet = true;
    s.render.width = s.render.height = 64;
    s.render.stepMm = 1.0;
    s.render.background = glm::dvec3(0.08, 0.08, 0.1);
    s.clip.technique = ClipTechnique::Analytic;
    s.clip.mode = ClipMode::Cut;
    ClipObject o;
    o.shape = ClipShape::sphere(glm::dvec3(40, -40, 40), 55.0);
    s.clip.objects = {o};
    out.emplace_back("fig9-sphere-cut", s);
  }
  {
    Scene s = out.front().second;
    s.clip.mode = ClipMode::Probe;
    ClipObject o;
    o.shape = ClipShape::torus(glm::dvec3(0), 40.0, 14.0);
    s.clip.objects = {o};
    out.emplace_back("fig9-torus-probe", s);
  }
  {
    Scene s;
    s.volume.phantom = "segmentation";
    s.volume.phantomSize = 48;
    s.tf = TransferFunction::preset("ct-soft-tissue");
    s.tfSet = true;
    s.render.width = s.render.height = 64;
    s.render.stepMm = 2.0;
    s.render.background = glm::dvec3(0.08, 0.08, 0.1);
    s.clip.technique = ClipTechnique::RayDepth;
    s.clip.mode = ClipMode::Probe;
    ClipObject o;
    o.labels = {2, 3};  // liver and kidney
    s.clip.objects = {o};
    out.emplace_back("segmentation-liver-kidney-probe", s);
  }
  return out;
}

void studyOne(Scene scene, const std::string& name, const StudyArgs& a, const study::StudyOptions& opt,
              const std::filesystem::path& out) {
  if (!a.size.empty()) parseImageSize("--size", a.size, scene.render.width, scene.render.height);
  LoadedScene loaded = loadSceneData(scene);
  for (const auto& n : loaded.notes) std::cerr << "incise study: " << n << "\n";
  if (a.convergence) {
    std::vector<double> steps = {4.0, 2.0, 1.0, 0.5};
    if (!opt.quick) steps.push_back(0.25);
    for (double& dx : steps) dx *= scene.render.stepMm;
    const auto points = study::runConvergence(scene, loaded.data, steps, opt.context, opt.progress);
    study::writeConvergence(points, name, out);
    std::cout << name << ": convergence of the clip-surface models at " << steps.size() << " steps written to "
              << out.string() << "\n";
    return;
  }
  const study::StudyResult r = study::runStudy(scene, loaded.data, name, opt);
  study::writeOutputs(r, out);
  size_t drawn = 0;
  for (const auto& row : r.rows) drawn += row.drawn;
  std::cout << name << ": " << drawn << " combinations drawn, " << (r.rows.size() - drawn) << " refused, "
            << r.front.size() << " on the Pareto front, " << r.wallSeconds << " s\n"
            << r.recommendation << "\n";
}

int runStudy(const StudyArgs& a) {
  if (a.out.empty()) throw UsageError("--out: required (the output folder)");
  if (a.scene.empty() == a.suite.empty()) throw UsageError("give either --scene FILE.json or --suite phantoms");
  study::StudyOptions opt;
  opt.quick = a.quick;
  if (a.targetError >= 0.0) opt.targetError = a.targetError;
  if (a.budgetMs >= 0.0) opt.budgetMs = a.budgetMs;
  if (a.frames > 0) opt.frames = a.frames;
  opt.context = a.context;
  if (!a.noCache) opt.cacheDir = !a.cache.empty() ? std::filesystem::path(a.cache) : GeometryCache::defaultDirectory();
  opt.progress = true;
  const std::filesystem::path out = a.out;

  if (!a.suite.empty()) {
    std::ostringstream md;
    md << "# Accuracy study: the phantom suite\n\n| scene | recommendation |\n|---|---|\n";
    for (auto& [name, scene] : phantomSuite()) {
      studyOne(scene, name, a, opt, out / name);
      std::ifstream rec(out / name / "recommendation.txt");
      std::string line;
      std::getline(rec, line);
      md << "| [" << name << "](" << name << "/study.md) | " << line << " |\n";
    }
    const std::string text = md.str();
    writeFileAtomically(out / "suite.md", std::vector<uint8_t>(text.begin(), text.end()));
    return 0;
  }
  Scene scene = readSceneFile(a.scene);  // InputError names the file and field
  studyOne(scene, std::filesystem::path(a.scene).stem().string(), a, opt, out);
  return 0;
}

}  // namespace

void addStudyCommand(CLI::App& root) {
  auto a = std::make_shared<StudyArgs>();
  CLI::App& cmd = addCommand(root, "study",
                             "what accuracy costs in time: every technique and setting on a scene, timed and judged");
  cmd.footer(
      "Renders the scene with every renderer, clip technique and setting that applies to it (step length,\n"
      "clip-texture spacing, peel-layer cap, gradient mode, clip-surface model, image size), times each\n"
      "(median of repeated frames after a warm-up, glFinish + CPU clock) and measures its error against the\n"
      "CPU reference: the implementation error (same representation, same step) and the total error (exact\n"
      "geometry, fine step). Writes DIR/study.csv, study.md, error-vs-time.png/.svg (Pareto front),\n"
      "front-strip.png and recommendation.txt.");
  cmd.add_option("--scene", a->scene, "the scene (incise render --save-scene writes one)")->type_name("FILE.json");
  cmd.add_option("--suite", a->suite, "the built-in phantom scenes instead, one folder each, plus DIR/suite.md")
      ->type_name("phantoms")
      ->check(oneOf({"phantoms"}));
  cmd.add_option("--out", a->out, "output folder (created); required")->type_name("DIR");
  cmd.add_flag("--quick", a->quick, "a coarse sweep: two steps, the scene's other settings, 3 frames");
  cmd.add_option("--target-error", a->targetError, "RMSE for the recommendation (default 0.01)")
      ->type_name("E")
      ->check(numberIn(0.0, 1.0));
  cmd.add_option("--budget-ms", a->budgetMs,
                 "frame budget for the recommendation (default: the time of the scene's own setting)")
      ->type_name("T")
      ->check(numberIn(0.0, 1e9));
  cmd.add_option("--frames", a->frames, "timed frames per combination (default 5, quick 3)")
      ->type_name("N")
      ->check(integerIn(1, 1000));
  cmd.add_option("--size", a->size, "override the scene's image size")->type_name("WxH")->check(imageSizeValue());
  cmd.add_flag("--convergence", a->convergence,
               "instead of the sweep: the clip-surface models as dx -> 0 (the scene's step x 4, 2, 1, 1/2 and "
               "1/4; quick: to 1/2), GL ray caster and CPU reference against the reference at the finest dx / 4 "
               "(DIR/convergence.csv, convergence.png/.svg)");
  cmd.add_option("--context", a->context, "offscreen GL context (default osmesa)")
      ->type_name("osmesa|egl")
      ->check(oneOf({"osmesa", "egl"}));
  cmd.add_option("--cache", a->cache, "segment-mesh cache (default $XDG_CACHE_HOME/incise)")->type_name("DIR");
  cmd.add_flag("--no-cache", a->noCache, "bypass the segment-mesh cache");
  onRun(cmd, [a] { return runStudy(*a); });
}

}  // namespace incise::app
