#include "app/clip_options.h"

#include "app/cli.h"

namespace incise::app {

void addClipOptions(CLI::App& cmd, ClipArgs& a) {
  const std::string group = "Clipping (replaces the scene file's clip objects)";
  cmd.add_option("--cut-labels", a.cutLabels, "cut these segments of the label map away")
      ->type_name("N[,M...]")
      ->check(labelList())
      ->group(group);
  cmd.add_option("--probe-labels", a.probeLabels, "keep only these segments (a probe)")
      ->type_name("N[,M...]")
      ->check(labelList())
      ->group(group);
  cmd.add_option("--clip-sphere", a.spheres, "a clip sphere (mm); may be repeated")
      ->type_name("X,Y,Z,R")
      ->check(numberList(4, 4, "X,Y,Z,R"))
      ->group(group);
  cmd.add_option("--clip-box", a.boxes, "an axis-aligned clip box by centre and half extents (mm); may be repeated")
      ->type_name("X,Y,Z,HX,HY,HZ")
      ->check(numberList(6, 6, "X,Y,Z,HX,HY,HZ"))
      ->group(group);
  cmd.add_option("--clip-plane", a.planes,
                 "the half-space behind the plane through X,Y,Z with normal N (a cut keeps the side N points to)")
      ->type_name("X,Y,Z,NX,NY,NZ")
      ->check(numberList(6, 6, "X,Y,Z,NX,NY,NZ"))
      ->group(group);
  cmd.add_option("--clip-mode", a.mode, "cut (default) or probe, for the shapes")
      ->type_name(enumChoices<ClipMode>("|"))
      ->check(enumValue<ClipMode>())
      ->group(group);
  cmd.add_option("--clip-combine", a.combine, "how several clip objects combine (default union)")
      ->type_name(enumChoices<ClipCombine>("|"))
      ->check(enumValue<ClipCombine>())
      ->group(group);
  cmd.add_option("--technique", a.technique,
                 "the clip technique (default: analytic for shapes alone, ray-depth with segments)")
      ->type_name("NAME")
      ->check(enumValue<ClipTechnique>())
      ->group(group);
  cmd.add_option("--clip-surface", a.clipSurface, "lighting of the clip surface (turns shading on)")
      ->type_name(enumChoices<ClipSurfaceModel>("|"))
      ->check(enumValue<ClipSurfaceModel>())
      ->group(group);
}

void applyClipOptions(const ClipArgs& a, Scene& scene, std::vector<std::string>& notes) {
  if (!a.cutLabels.empty() && !a.probeLabels.empty())
    throw UsageError("--cut-labels and --probe-labels: give one of them (a clip is either a cut or a probe)");
  ClipSettings& clip = scene.clip;
  if (a.any()) {
    std::optional<ClipMode> mode;
    if (!a.mode.empty()) mode = enumFromName<ClipMode>(a.mode);
    if (!a.cutLabels.empty() || !a.probeLabels.empty()) {
      const ClipMode labelMode = a.cutLabels.empty() ? ClipMode::Probe : ClipMode::Cut;
      if (mode && *mode != labelMode)
        throw UsageError(std::string("--clip-mode ") + enumName(*mode) + " contradicts " +
                         (labelMode == ClipMode::Cut ? "--cut-labels" : "--probe-labels"));
      mode = labelMode;
    }
    clip.objects.clear();
    clip.mode = mode.value_or(ClipMode::Cut);
    if (!a.cutLabels.empty() || !a.probeLabels.empty()) {
      ClipObject o;
      o.labels =
          a.cutLabels.empty() ? parseLabels("--probe-labels", a.probeLabels) : parseLabels("--cut-labels", a.cutLabels);
      clip.objects.push_back(o);
    }
    for (const auto& s : a.spheres) {
      const auto v = parseNumbers("--clip-sphere", s);
      if (!(v[3] > 0)) throw UsageError("--clip-sphere: expected a radius > 0, got '" + s + "'");
      ClipObject o;
      o.shape = ClipShape::sphere({v[0], v[1], v[2]}, v[3]);
      clip.objects.push_back(o);
    }
    for (const auto& s : a.boxes) {
      const auto v = parseNumbers("--clip-box", s);
      if (!(v[3] > 0 && v[4] > 0 && v[5] > 0))
        throw UsageError("--clip-box: expected half extents > 0, got '" + s + "'");
      ClipObject o;
      o.shape = ClipShape::box({v[0], v[1], v[2]}, {v[3], v[4], v[5]});
      clip.objects.push_back(o);
    }
    for (const auto& s : a.planes) {
      const auto v = parseNumbers("--clip-plane", s);
      const glm::dvec3 n(v[3], v[4], v[5]);
      if (glm::length(n) < 1e-12) throw UsageError("--clip-plane: expected a non-zero normal, got '" + s + "'");
      ClipObject o;
      // ClipShape::halfSpace's inside is behind the plane, opposite its outward normal.
      o.shape = ClipShape::halfSpace({v[0], v[1], v[2]}, glm::normalize(n));
      clip.objects.push_back(o);
    }
    bool segments = false;
    for (const auto& o : clip.objects) segments = segments || !o.labels.empty();
    clip.technique = segments ? ClipTechnique::RayDepth : ClipTechnique::Analytic;
  } else if (!a.mode.empty()) {
    clip.mode = enumFromName<ClipMode>(a.mode);
  }
  if (!a.combine.empty()) clip.combine = enumFromName<ClipCombine>(a.combine);
  if (!a.technique.empty()) clip.technique = enumFromName<ClipTechnique>(a.technique);
  if (clip.technique != ClipTechnique::None && clip.objects.empty())
    throw UsageError(std::string("--technique ") + enumName(clip.technique) +
                     ": no clip object (give --cut-labels, --probe-labels or a --clip-* shape, or a scene file's)");
  if (!a.clipSurface.empty()) {
    scene.shading.clipSurface = enumFromName<ClipSurfaceModel>(a.clipSurface);
    if (!scene.shading.enabled && scene.shading.clipSurface != ClipSurfaceModel::None) {
      scene.shading.enabled = true;
      if (scene.shading.lights.empty()) scene.shading.lights.push_back(Light{});
      notes.push_back("--clip-surface: shading turned on with a headlight (the clip surface is lit)");
    }
  }
}

}  // namespace incise::app
