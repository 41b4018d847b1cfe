// incise render: one scene to one image (or a set of views), offscreen.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/cli.h"
#include "app/clip_options.h"
#include "app/commands.h"
#include "app/framing.h"
#include "app/image_output.h"
#include "app/legend.h"
#include "app/render_backend.h"
#include "app/scene_data.h"
#include "app/scene_file.h"
#include "app/views.h"
#include "io/error.h"
#include "segmentation/geometry_cache.h"

namespace incise::app {

namespace {

// The options as given (empty: not given, so the scene file's value stays).
struct RenderArgs {
  std::string volume, phantom, labels, series, scene, out, size, camera, projection, tf, window, level, step,
      referenceStep, reference, backend = "gl", renderer, context = "osmesa", cache, report, saveScene, phantomSize;
  bool floatOutput = false, noCache = false;
  // Output for illustrations.
  std::string frame, background, bitDepth, samples, views, turntable, legend;
  ClipArgs clip;
};

// --background, --bit-depth, --samples.
void applyOutputOptions(const RenderArgs& a, Scene& scene) {
  RenderSettings& r = scene.render;
  if (a.background == "transparent") {
    r.transparentBackground = true;
  } else if (!a.background.empty()) {
    const auto c = parseNumbers("--background", a.background);
    for (double v : c)
      if (v < 0.0 || v > 1.0)
        throw UsageError("--background: expected R,G,B in [0, 1] or transparent, got '" + a.background + "'");
    r.background = glm::dvec3(c[0], c[1], c[2]);
    r.transparentBackground = false;
  }
  if (!a.bitDepth.empty()) r.bitDepth = std::stoi(a.bitDepth);
  if (!a.samples.empty()) r.samples = std::stoi(a.samples);
  if (std::max(r.width, r.height) * r.samples > 16384)
    throw UsageError("--samples: " + std::to_string(r.samples) + " x " + std::to_string(std::max(r.width, r.height)) +
                     " pixels is more than 16384 a side; lower --samples or --size");
}

// The scene the options describe: the default scene, a scene file or a volume, then
// every option given on top.
Scene sceneFromArgs(const RenderArgs& a) {
  Scene scene = defaultScene();
  if (!a.scene.empty()) scene = readSceneFile(a.scene);
  if (!a.volume.empty() || !a.phantom.empty()) {
    if (!a.volume.empty() && !a.phantom.empty()) throw UsageError("give either VOLUME or --phantom, not both");
    // A volume given on the command line replaces the default scene's content.
    if (a.scene.empty()) {
      scene = Scene{};
      scene.render = defaultScene().render;
    }
    scene.volume = VolumeSource{};
    if (!a.volume.empty())
      scene.volume.path = a.volume;
    else
      scene.volume.phantom = a.phantom;
  }
  if (!a.labels.empty()) scene.volume.labelsPath = a.labels;
  if (!a.series.empty()) scene.volume.series = a.series;
  if (!a.phantomSize.empty()) scene.volume.phantomSize = std::stoi(a.phantomSize);
  if (!a.size.empty()) parseImageSize("--size", a.size, scene.render.width, scene.render.height);
  if (!a.step.empty()) scene.render.stepMm = std::stod(a.step);
  if (!a.referenceStep.empty()) scene.render.referenceStepMm = std::stod(a.referenceStep);
  if (!a.reference.empty()) scene.render.reference = enumFromName<ReferenceMode>(a.reference);
  scene.render.floatOutput = scene.render.floatOutput || a.floatOutput;
  if (!a.renderer.empty()) scene.render.renderer = enumFromName<RendererChoice>(a.renderer);
  if (!a.projection.empty()) scene.camera.projection = enumFromName<Projection>(a.projection);
  if (!a.tf.empty()) {
    if (a.tf.size() > 5 && a.tf.substr(a.tf.size() - 5) == ".json") {
      scene.tf = readTransferFunctionFile(a.tf);  // InputError names the file and field
    } else {
      try {
        scene.tf = TransferFunction::preset(a.tf);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--tf: ") + e.what() + " (or a .json transfer-function file)");
      }
    }
    scene.tfSet = true;
  }
  return scene;
}

// --camera AZ,EL[,DIST]: the orbit angles, framing `corners` (at DIST mm when given).
void applyCameraOption(const RenderArgs& a, Scene& scene, const std::vector<glm::dvec3>& corners) {
  if (a.camera.empty()) return;
  const auto c = parseNumbers("--camera", a.camera);
  if (c.size() == 3 && !(c[2] > 0)) throw UsageError("--camera: expected a distance > 0");
  if (c[1] < -90 || c[1] > 90) throw UsageError("--camera: expected an elevation in [-90, 90], got '" + a.camera + "'");
  Camera framed;
  framed.azimuthDeg = c[0];
  framed.elevationDeg = c[1];
  framed.projection = scene.camera.projection;
  framed.fovYDeg = scene.camera.fovYDeg;
  scene.camera = framed;
  frameCamera(scene, corners);
  if (c.size() == 3) {  // the same target, from the distance asked for
    scene.camera.distance = c[2];
    frameCamera(scene, corners, Camera::Keep{true, true, false, false});
  }
}

// The views asked for (--views, --turntable); empty: the scene's one camera.
std::vector<ViewAngles> viewsFromArgs(const RenderArgs& a, const Scene& scene) {
  if (!a.views.empty() && !a.turntable.empty()) throw UsageError("--views and --turntable: give one of them");
  if (!a.views.empty()) return parseViews("--views", a.views);
  if (!a.turntable.empty())
    return turntable(std::stoi(a.turntable), scene.camera.azimuthDeg, scene.camera.elevationDeg);
  return {};
}

struct Outputs {
  std::filesystem::path image, report, scene;
};

// Renders `scene` and writes what was asked for; returns the image (straight alpha).
ImageRGBA renderAndWrite(const RenderArgs& a, const Scene& scene, const VolumeData& data, const Outputs& out) {
  RenderReport report;
  if (!cameraSeesVolume(scene.camera, data.grid, scene.render.width, scene.render.height))
    report.warnings.push_back(cameraSeesNothingWarning(scene.camera, data.grid));
  const std::filesystem::path cacheDir =
      a.noCache ? std::filesystem::path()
                : (a.cache.empty() ? GeometryCache::defaultDirectory() : std::filesystem::path(a.cache));
  OutputImage image = renderOutputImage(scene, data, a.backend, a.context, report, cacheDir);
  writeOutputPng(out.image, image, scene.render);
  if (scene.render.floatOutput) writePfm(std::filesystem::path(out.image).replace_extension(".pfm"), image.image);
  if (!out.report.empty()) {
    const std::string j = report.toJson() + "\n";
    writeFileAtomically(out.report, std::vector<uint8_t>(j.begin(), j.end()));
  }
  if (!out.scene.empty()) writeSceneFile(out.scene, scene);
  for (const auto& n : report.notes) std::cerr << "incise render: " << n << "\n";
  for (const auto& w : report.warnings) std::cerr << "incise render: warning: " << w << "\n";
  std::cout << "wrote " << std::filesystem::absolute(out.image).lexically_normal().string() << " (" << image.image.width
            << "x" << image.image.height << ", " << report.backend << ", " << report.frameMs << " ms)\n";
  if (image.premultiplied)
    for (size_t p = 0; p < image.image.rgba.size(); p += 4) {
      const float al = image.image.rgba[p + 3];
      for (int c = 0; c < 3; ++c) image.image.rgba[p + c] = al > 0.0f ? image.image.rgba[p + c] / al : 0.0f;
    }
  return image.image;
}

std::string angleCaption(const ViewAngles& v) {
  std::ostringstream s;
  s << "az " << v.azimuthDeg << "  el " << v.elevationDeg;
  return s.str();
}

int runRender(const RenderArgs& a) {
  if (a.out.empty()) throw UsageError("--out is required");
  Scene scene = sceneFromArgs(a);
  std::vector<std::string> notes;
  applyClipOptions(a.clip, scene, notes);
  applyOutputOptions(a, scene);
  viewsFromArgs(a, scene);  // bad --views fail before loading
  LoadedScene loaded = loadSceneData(scene);
  if (!a.legend.empty()) styleSegmentsForLegend(scene, loaded.data, notes);  // the image in the legend's colours
  // Window/level adjust whatever transfer function the scene ended up with.
  if (!a.window.empty()) scene.tf.window = std::stod(a.window);
  if (!a.level.empty()) scene.tf.level = std::stod(a.level);
  const FrameMode frame = a.frame.empty() ? FrameMode::Content : enumFromName<FrameMode>(a.frame);
  const std::vector<glm::dvec3> corners = framedPoints(scene, loaded.data, frame, &notes);
  applyCameraOption(a, scene, corners);
  if (!a.frame.empty() && a.camera.empty()) frameCamera(scene, corners);  // the scene's angles, framed anew
  const std::vector<ViewAngles> views = viewsFromArgs(a, scene);          // a turntable starts at the camera's angles
  for (const auto& n : loaded.notes) std::cerr << "incise render: " << n << "\n";
  for (const auto& n : notes) std::cerr << "incise render: " << n << "\n";

  if (views.empty()) {
    renderAndWrite(a, scene, loaded.data, {a.out, a.report, a.saveScene});
  } else {
    std::vector<ImageRGBA> frames;
    std::vector<std::string> captions;
    for (size_t i = 0; i < views.size(); ++i) {
      Scene v = scene;
      v.camera.azimuthDeg = views[i].azimuthDeg;
      v.camera.elevationDeg = views[i].elevationDeg;
      frameCamera(v, corners);
      auto numbered = [&](const std::string& p) {
        return p.empty() ? std::filesystem::path() : numberedPath(p, i, views.size());
      };
      frames.push_back(renderAndWrite(a, v, loaded.data, {numbered(a.out), numbered(a.report), numbered(a.saveScene)}));
      captions.push_back(angleCaption(views[i]));
    }
    const auto sheet = sheetPath(a.out);
    writePng(sheet, contactSheet(frames, captions));
    std::cout << "wrote " << std::filesystem::absolute(sheet).lexically_normal().string() << " (contact sheet, "
              << frames.size() << " views)\n";
  }
  if (!a.legend.empty()) {
    const auto entries = legendEntries(scene, loaded.data);
    if (entries.empty())
      std::cerr << "incise render: note: --legend: the scene has no label map, so the legend lists no segments\n";
    writePng(a.legend, legendImage(entries));
    std::cout << "wrote " << std::filesystem::absolute(a.legend).lexically_normal().string() << " (legend, "
              << entries.size() << " segments)\n";
  }
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& root) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App& cmd = addCommand(root, "render", "render a volume or phantom to an image (offscreen)");
  cmd.footer(
      "With no volume, scene or phantom, renders the built-in default scene.\n"
      "Options given with --scene override the scene file's values.");
  cmd.add_option("VOLUME", a->volume, "NIfTI (.nii, .nii.gz), NRRD (.nrrd, .nhdr) or a DICOM folder");
  cmd.add_option("--phantom", a->phantom, "fig9 | segmentation | segmentation-aniso | segmentation-oblique")
      ->type_name("NAME");
  cmd.add_option("--phantom-size", a->phantomSize, "phantom grid size in voxels (0: the phantom's default)")
      ->type_name("N")
      ->check(integerIn(0, 1024));
  cmd.add_option("--labels", a->labels, "label map for the volume")->type_name("FILE");
  cmd.add_option("--series", a->series, "DICOM folder with several series: which one")->type_name("N|UID");
  cmd.add_option("--scene", a->scene, "a scene file (options given here override it)")->type_name("FILE.json");
  cmd.add_option("--out", a->out, "output image (written only when the render succeeds); required")
      ->type_name("FILE.png");
  cmd.add_option("--size", a->size, "image size in pixels (default 512x512)")
      ->type_name("WxH")
      ->check(imageSizeValue());
  cmd.add_option("--camera", a->camera, "orbit camera angles in degrees (and distance in mm), framing the volume")
      ->type_name("AZ,EL[,DIST]")
      ->check(numberList(2, 3, "AZ,EL or AZ,EL,DIST"));
  cmd.add_option("--projection", a->projection)
      ->type_name(enumChoices<Projection>("|"))
      ->check(enumValue<Projection>());
  cmd.add_option("--tf", a->tf,
                 "ct-bone | ct-soft-tissue | ct-angio | mr-default | fig9 | grayscale, or a .json file: "
                 "{\"window\", \"level\", \"points\": [[u, r, g, b, opacity], ...]}")
      ->type_name("PRESET|FILE");
  cmd.add_option("--window", a->window, "transfer-function window (physical units, e.g. HU)")
      ->type_name("W")
      ->check(numberIn(1e-9, 1e9));
  cmd.add_option("--level", a->level, "transfer-function level")->type_name("L")->check(numberIn(-1e9, 1e9));
  cmd.add_option("--step", a->step, "sampling distance dx along the ray (default 0.5 mm)")
      ->type_name("MM")
      ->check(numberIn(1e-3, 100.0));
  cmd.add_option("--reference-step", a->referenceStep, "the CPU reference's step (default dx / 4)")
      ->type_name("MM")
      ->check(numberIn(1e-3, 100.0));
  cmd.add_option("--reference", a->reference,
                 "with --backend cpu: judge with the exact geometry (default), or evaluate what the GL technique "
                 "evaluates (its clip texture, tessellated mesh, transfer table, gradient texture, at its step): GL "
                 "against that is the implementation error")
      ->type_name(enumChoices<ReferenceMode>("|"))
      ->check(enumValue<ReferenceMode>());
  cmd.add_option("--backend", a->backend, "GL (default) or the CPU reference")
      ->type_name("gl|cpu")
      ->check(oneOf({"gl", "cpu"}));
  cmd.add_option("--renderer", a->renderer,
                 "which GL renderer (auto: the ray caster unless the clip technique is one of the paper's slice "
                 "techniques)")
      ->type_name(enumChoices<RendererChoice>("|"))
      ->check(enumValue<RendererChoice>());
  cmd.add_option("--context", a->context, "offscreen GL context (default osmesa)")
      ->type_name("osmesa|egl")
      ->check(oneOf({"osmesa", "egl"}));
  cmd.add_option("--report", a->report, "write the render report (timings, layers, warnings)")->type_name("FILE.json");
  cmd.add_option("--cache", a->cache, "cache for segment meshes (default $XDG_CACHE_HOME/incise)")->type_name("DIR");
  cmd.add_flag("--no-cache", a->noCache, "do not read or write the geometry cache");
  cmd.add_option("--save-scene", a->saveScene, "write the complete scene used, to reproduce the image exactly")
      ->type_name("FILE.json");
  cmd.add_flag("--float", a->floatOutput, "also write a float image (IMAGE.pfm)");
  const std::string out = "Output for illustrations";
  cmd.add_option("--frame", a->frame,
                 "what fills 90% of the image's binding side: the grid's box, what the transfer function shows "
                 "(default), or what of that stays visible after clipping")
      ->type_name(enumChoices<FrameMode>("|"))
      ->check(enumValue<FrameMode>())
      ->group(out);
  cmd.add_option("--background", a->background,
                 "background colour (0..1 each), or transparent: an RGBA PNG whose alpha is the volume's coverage")
      ->type_name("R,G,B|transparent")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            return s == "transparent" ? std::string() : numberList(3, 3, "R,G,B or transparent")(s);
          },
          ""))
      ->group(out);
  cmd.add_option("--bit-depth", a->bitDepth, "PNG bits per channel (default 8)")
      ->type_name("8|16")
      ->check(oneOf({"8", "16"}))
      ->group(out);
  cmd.add_option("--samples", a->samples,
                 "supersampling: N x N samples per pixel (the image rendered at N x the size, box filtered)")
      ->type_name("N")
      ->check(integerIn(1, 8))
      ->group(out);
  cmd.add_option("--views", a->views,
                 "several views: numbered images IMAGE_000.png ... and a contact sheet IMAGE_sheet.png")
      ->type_name("AZ,EL;AZ,EL...")
      ->group(out);
  cmd.add_option("--turntable", a->turntable,
                 "N views around the superior axis from the camera's azimuth, at its elevation (as --views)")
      ->type_name("N")
      ->check(integerIn(1, 360))
      ->group(out);
  cmd.add_option("--legend", a->legend,
                 "also write a legend image: the segments' names and colours (a scene that styles no segment is "
                 "drawn in the label table's colours)")
      ->type_name("FILE.png")
      ->group(out);
  addClipOptions(cmd, a->clip);
  onRun(cmd, [a] { return runRender(*a); });
}

}  // namespace incise::app
