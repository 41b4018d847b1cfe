// incise render: one scene to one image, offscreen.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/arg_parser.h"
#include "app/commands.h"
#include "app/render_backend.h"
#include "app/scene_data.h"
#include "app/scene_file.h"
#include "io/error.h"
#include "segmentation/geometry_cache.h"

namespace incise::app {

namespace {
constexpr const char* kUsage = R"(usage: incise render [VOLUME | --phantom NAME] [options] --out IMAGE.png

  VOLUME               NIfTI (.nii, .nii.gz), NRRD (.nrrd, .nhdr) or a DICOM folder
  --phantom NAME       fig9 | segmentation | segmentation-aniso | segmentation-oblique
  --labels FILE        label map for the volume
  --series N|UID       DICOM folder with several series
  --scene FILE.json    a scene file (options given here override it)
  --out FILE.png       output image (written only when the render succeeds)
  --size WxH           image size (default 512x512)
  --camera AZ,EL[,DIST]  orbit camera angles in degrees (and distance in mm)
  --projection perspective|orthographic
  --tf PRESET|FILE     ct-bone | ct-soft-tissue | ct-angio | mr-default | fig9 | grayscale,
                       or a .json file: {"window", "level", "points": [[u, r, g, b, opacity], ...]}
  --window W --level L transfer-function window/level (physical units, e.g. HU)
  --step MM            sampling distance dx along the ray (default 0.5 mm)
  --reference-step MM  the CPU reference's step (default dx / 4)
  --backend gl|cpu     GL (default) or the CPU reference
  --renderer auto|ray|slice  which GL renderer (auto: the ray caster unless the clip
                       technique is one of the paper's slice techniques)
  --context osmesa|egl offscreen GL context (default osmesa)
  --report FILE.json   write the render report (timings, layers, warnings)
  --cache DIR          cache for segment meshes (default $XDG_CACHE_HOME/incise); --no-cache to bypass
  --save-scene FILE    write the complete scene used, to reproduce the image exactly
  --float              also write a float image (IMAGE.pfm)

With no volume, scene or phantom, renders the built-in default scene.
)";
}  // namespace

int runRender(const Args& args) {
  try {
    ArgParser p(args,
                {"phantom", "labels", "series", "scene", "out", "size", "camera", "projection", "tf", "window",
                 "level", "step", "reference-step", "backend", "renderer", "context", "cache", "report", "save-scene", "phantom-size"},
                {"float", "no-cache"});
    if (p.help()) {
      std::cout << kUsage;
      return 0;
    }
    if (p.positional().size() > 1) throw UsageError("expected at most one VOLUME argument");
    const std::string out = p.require("out");

    Scene scene = defaultScene();
    if (auto sf = p.get("scene")) scene = readSceneFile(*sf);
    if (!p.positional().empty() || p.has("phantom")) {
      if (!p.positional().empty() && p.has("phantom")) throw UsageError("give either VOLUME or --phantom, not both");
      // A volume given on the command line replaces the default scene's content.
      if (!p.has("scene")) {
        scene = Scene{};
        scene.render = defaultScene().render;
      }
      scene.volume = VolumeSource{};
      if (!p.positional().empty()) scene.volume.path = p.positional()[0];
      else scene.volume.phantom = *p.get("phantom");
    }
    if (auto v = p.get("labels")) scene.volume.labelsPath = *v;
    if (auto v = p.get("series")) scene.volume.series = *v;
    scene.volume.phantomSize = p.integer("phantom-size", scene.volume.phantomSize, 0, 1024);
    p.size("size", scene.render.width, scene.render.height);
    scene.render.stepMm = p.number("step", scene.render.stepMm, 1e-3, 100.0);
    scene.render.referenceStepMm = p.number("reference-step", scene.render.referenceStepMm, 1e-3, 100.0);
    scene.render.floatOutput = scene.render.floatOutput || p.has("float");
    if (auto v = p.get("renderer")) {
      if (*v == "auto") scene.render.renderer = RendererChoice::Auto;
      else if (*v == "ray") scene.render.renderer = RendererChoice::Ray;
      else if (*v == "slice") scene.render.renderer = RendererChoice::Slice;
      else throw UsageError("--renderer: expected auto, ray or slice, got '" + *v + "'");
    }
    if (auto v = p.get("tf")) {
      if (v->size() > 5 && v->substr(v->size() - 5) == ".json") {
        scene.tf = readTransferFunctionFile(*v);  // InputError names the file and field
      } else {
        try {
          scene.tf = TransferFunction::preset(*v);
        } catch (const std::invalid_argument& e) {
          throw UsageError(std::string("--tf: ") + e.what() + " (or a .json transfer-function file)");
        }
      }
      scene.tfSet = true;
    }
    LoadedScene loaded = loadSceneData(scene);
    // Window/level adjust whatever transfer function the scene ended up with.
    scene.tf.window = p.number("window", scene.tf.window, 1e-9, 1e9);
    scene.tf.level = p.number("level", scene.tf.level, -1e9, 1e9);
    if (p.has("camera")) {
      const auto c = p.numbers("camera");
      if (c.size() < 2 || c.size() > 3) throw UsageError("--camera: expected AZ,EL or AZ,EL,DIST");
      Camera framed = Camera::framing(loaded.data.grid.centre(), loaded.data.grid.diagonal(), c[0], c[1]);
      if (c.size() == 3) {
        if (!(c[2] > 0)) throw UsageError("--camera: expected a distance > 0");
        framed.distance = c[2];
        framed.nearMm = std::max(1.0, c[2] - loaded.data.grid.diagonal());
        framed.farMm = c[2] + loaded.data.grid.diagonal();
      }
      framed.projection = scene.camera.projection;
      scene.camera = framed;
    }
    if (auto v = p.get("projection")) {
      if (*v == "perspective") scene.camera.projection = Projection::Perspective;
      else if (*v == "orthographic") scene.camera.projection = Projection::Orthographic;
      else throw UsageError("--projection: expected perspective or orthographic, got '" + *v + "'");
    }
    for (const auto& n : loaded.notes) std::cerr << "incise render: " << n << "\n";

    RenderReport report;
    const std::filesystem::path cacheDir =
        p.has("no-cache") ? std::filesystem::path() : std::filesystem::path(p.get("cache").value_or(GeometryCache::defaultDirectory().string()));
    const ImageRGBA image = renderScene(scene, loaded.data, p.get("backend").value_or("gl"),
                                        p.get("context").value_or("osmesa"), report, cacheDir);
    writePng(out, image);
    if (scene.render.floatOutput) writePfm(std::filesystem::path(out).replace_extension(".pfm"), image);
    if (auto r = p.get("report")) {
      const std::string j = report.toJson() + "\n";
      writeFileAtomically(*r, std::vector<uint8_t>(j.begin(), j.end()));
    }
    if (auto s = p.get("save-scene")) writeSceneFile(*s, scene);
    for (const auto& n : report.notes) std::cerr << "incise render: " << n << "\n";
    for (const auto& w : report.warnings) std::cerr << "incise render: warning: " << w << "\n";
    std::cout << "wrote " << std::filesystem::absolute(out).lexically_normal().string() << " (" << image.width << "x"
              << image.height << ", " << report.backend << ", " << report.frameMs << " ms)\n";
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "incise render: " << e.what() << "\n(see incise render --help)\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "incise render: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace incise::app
