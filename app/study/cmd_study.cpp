// incise study: what accuracy costs in time on a scene (issue 16). One entry point,
// runStudy(args), with its own argument handling so any CLI parser can register it.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "app/scene_data.h"
#include "app/scene_file.h"
#include "app/study/study.h"
#include "io/error.h"
#include "segmentation/geometry_cache.h"

namespace incise::app {

namespace {

constexpr const char* kUsage = R"(usage: incise study --scene S.json --out DIR [options]
       incise study --suite phantoms --out DIR [options]

Renders the scene with every renderer, clip technique and setting that applies to it
(step length, clip-texture spacing, peel-layer cap, gradient mode, clip-surface model,
image size), times each (median of repeated frames after a warm-up, glFinish + CPU
clock) and measures its error against the CPU reference: the implementation error (same
representation, same step) and the total error (exact geometry, fine step). Writes
DIR/study.csv, study.md, error-vs-time.png/.svg (Pareto front), front-strip.png and
recommendation.txt.

  --scene FILE.json     the scene (incise render --save-scene writes one)
  --suite phantoms      the built-in phantom scenes instead, one folder each, plus DIR/suite.md
  --out DIR             output folder (created)
  --quick               a coarse sweep: two steps, the scene's other settings, 3 frames
  --target-error E      RMSE for the recommendation (default 0.01)
  --budget-ms T         frame budget for the recommendation (default: the scene's own setting's time)
  --frames N            timed frames per combination (default 5, quick 3)
  --size WxH            override the scene's image size
  --convergence         instead of the sweep: the clip-surface models as dx -> 0 (the scene's
                        step x 4, 2, 1, 1/2 and 1/4; quick: to 1/2), GL ray caster and CPU
                        reference against the reference at the finest dx / 4
                        (DIR/convergence.csv, convergence.png/.svg)
  --context osmesa|egl  offscreen GL context (default osmesa)
  --cache DIR           segment-mesh cache (default $XDG_CACHE_HOME/incise); --no-cache to bypass
)";

struct StudyUsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ParsedArgs {
  std::map<std::string, std::string> values;
  std::set<std::string> switches;
  bool has(const std::string& f) const { return values.count(f) || switches.count(f); }
};

ParsedArgs parse(const std::vector<std::string>& args) {
  static const std::set<std::string> valued = {"scene",  "suite", "out",     "target-error", "budget-ms",
                                               "frames", "size",  "context", "cache"};
  static const std::set<std::string> switches = {"quick", "convergence", "no-cache", "help"};
  ParsedArgs a;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& s = args[i];
    if (s == "-h") {
      a.switches.insert("help");
      continue;
    }
    if (s.rfind("--", 0) != 0) throw StudyUsageError("unexpected argument '" + s + "'");
    const std::string f = s.substr(2);
    if (switches.count(f)) {
      a.switches.insert(f);
    } else if (valued.count(f)) {
      if (i + 1 >= args.size()) throw StudyUsageError("--" + f + ": expected a value");
      a.values[f] = args[++i];
    } else {
      throw StudyUsageError("unknown option '" + s + "'");
    }
  }
  return a;
}

double number(const ParsedArgs& a, const std::string& f, double lo, double hi) {
  const std::string& v = a.values.at(f);
  size_t used = 0;
  double d = 0;
  try {
    d = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !std::isfinite(d) || d < lo || d > hi) {
    std::ostringstream o;
    o << "--" << f << ": expected a number in [" << lo << ", " << hi << "], got '" << v << "'";
    throw StudyUsageError(o.str());
  }
  return d;
}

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

void studyOne(Scene scene, const std::string& name, const ParsedArgs& a, const study::StudyOptions& opt,
              const std::filesystem::path& out) {
  if (a.values.count("size")) {
    const std::string& v = a.values.at("size");
    int w = 0, h = 0;
    char x = 0, extra = 0;
    std::istringstream in(v);
    if (!(in >> w >> x >> h) || x != 'x' || in >> extra || w < 1 || h < 1 || w > 8192 || h > 8192)
      throw StudyUsageError("--size: expected WxH (1..8192), got '" + v + "'");
    scene.render.width = w;
    scene.render.height = h;
  }
  LoadedScene loaded = loadSceneData(scene);
  for (const auto& n : loaded.notes) std::cerr << "incise study: " << n << "\n";
  if (a.has("convergence")) {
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

}  // namespace

int runStudy(const std::vector<std::string>& args) {
  try {
    const ParsedArgs a = parse(args);
    if (a.has("help")) {
      std::cout << kUsage;
      return 0;
    }
    if (!a.values.count("out")) throw StudyUsageError("--out: required (the output folder)");
    if (a.values.count("scene") == a.values.count("suite"))
      throw StudyUsageError("give either --scene FILE.json or --suite phantoms");
    study::StudyOptions opt;
    opt.quick = a.has("quick");
    if (a.values.count("target-error")) opt.targetError = number(a, "target-error", 0.0, 1.0);
    if (a.values.count("budget-ms")) opt.budgetMs = number(a, "budget-ms", 0.0, 1e9);
    if (a.values.count("frames")) opt.frames = int(number(a, "frames", 1, 1000));
    if (a.values.count("context")) opt.context = a.values.at("context");
    if (opt.context != "osmesa" && opt.context != "egl")
      throw StudyUsageError("--context: expected osmesa or egl, got '" + opt.context + "'");
    if (!a.has("no-cache"))
      opt.cacheDir =
          a.values.count("cache") ? std::filesystem::path(a.values.at("cache")) : GeometryCache::defaultDirectory();
    opt.progress = true;
    const std::filesystem::path out = a.values.at("out");

    if (a.values.count("suite")) {
      if (a.values.at("suite") != "phantoms")
        throw StudyUsageError("--suite: expected 'phantoms', got '" + a.values.at("suite") + "'");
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
    const std::string scenePath = a.values.at("scene");
    Scene scene = readSceneFile(scenePath);  // InputError names the file and field
    studyOne(scene, std::filesystem::path(scenePath).stem().string(), a, opt, out);
    return 0;
  } catch (const StudyUsageError& e) {
    std::cerr << "incise study: " << e.what() << "\n(see incise study --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "incise study: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace incise::app
