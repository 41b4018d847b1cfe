#include "app/scene_file.h"

#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/error.h"
#include "io/image_write.h"

namespace incise {

using nlohmann::json;

namespace {

// A JSON object being read, which knows its path for error messages and rejects
// keys it does not know (a typo must not be silently ignored).
class Reader {
 public:
  Reader(const json& j, std::string file, std::string path) : j_(j), file_(std::move(file)), path_(std::move(path)) {
    if (!j_.is_object()) fail("", "expected an object");
  }
  ~Reader() = default;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(file_, join(key), what);
  }
  std::string join(const std::string& key) const {
    if (key.empty()) return path_;  // InputError leaves an empty field out
    return path_.empty() ? key : path_ + "." + key;
  }
  bool has(const std::string& key) {
    known_.insert(key);
    return j_.contains(key);
  }
  const json& raw(const std::string& key) {
    known_.insert(key);
    return j_.at(key);
  }
  double number(const std::string& key, double def, double lo = -1e300, double hi = 1e300) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_number()) fail(key, "expected a number, got " + std::string(v.type_name()));
    const double d = v.get<double>();
    if (!(d >= lo && d <= hi))
      fail(key, "expected a value in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(d));
    return d;
  }
  int integer(const std::string& key, int def, int lo, int hi) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_number_integer()) fail(key, "expected an integer, got " + v.dump());
    const long long d = v.get<long long>();
    if (d < lo || d > hi) fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(d));
    return int(d);
  }
  bool boolean(const std::string& key, bool def) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_boolean()) fail(key, "expected true or false, got " + v.dump());
    return v.get<bool>();
  }
  std::string string(const std::string& key, const std::string& def) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_string()) fail(key, "expected a string, got " + v.dump());
    return v.get<std::string>();
  }
  glm::dvec3 vec3(const std::string& key, glm::dvec3 def) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_array() || v.size() != 3) fail(key, "expected an array of 3 numbers, got " + v.dump());
    glm::dvec3 r;
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_number()) fail(key, "expected an array of 3 numbers, got " + v.dump());
      r[i] = v[i].get<double>();
    }
    return r;
  }
  template <class E>
  E choice(const std::string& key, E def, std::initializer_list<std::pair<const char*, E>> options) {
    if (!has(key)) return def;
    const std::string s = string(key, "");
    std::string names;
    for (const auto& [n, e] : options) {
      if (s == n) return e;
      names += (names.empty() ? "" : ", ") + std::string(n);
    }
    fail(key, "expected one of " + names + ", got '" + s + "'");
  }
  Reader child(const std::string& key) { return Reader(raw(key), file_, join(key)); }
  const std::string& file() const { return file_; }
  // Call after reading: any key not asked for is an error.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!known_.count(it.key())) fail(it.key(), "unknown field (misspelt?)");
  }

 private:
  static std::string fmt(double d) {
    std::ostringstream s;
    s << d;
    return s.str();
  }
  const json& j_;
  std::string file_, path_;
  std::set<std::string> known_;
};

glm::dmat3 readRotation(Reader& r, const std::string& key) {
  if (!r.has(key)) return glm::dmat3(1.0);
  const json& v = r.raw(key);
  if (!v.is_array() || v.size() != 9) r.fail(key, "expected 9 numbers (3x3 rotation, column-major)");
  glm::dmat3 m;
  for (int i = 0; i < 9; ++i) {
    if (!v[i].is_number()) r.fail(key, "expected 9 numbers");
    m[i / 3][i % 3] = v[i].get<double>();
  }
  const glm::dmat3 g = glm::transpose(m) * m;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (std::abs(g[a][b] - (a == b ? 1.0 : 0.0)) > 1e-6) r.fail(key, "expected an orthonormal rotation");
  return m;
}

glm::dmat4 readTransform(Reader& r, const std::string& key) {
  if (!r.has(key)) return glm::dmat4(1.0);
  const json& v = r.raw(key);
  if (!v.is_array() || v.size() != 16) r.fail(key, "expected 16 numbers (4x4 affine, column-major)");
  glm::dmat4 m;
  for (int i = 0; i < 16; ++i) {
    if (!v[i].is_number()) r.fail(key, "expected 16 numbers");
    m[i / 4][i % 4] = v[i].get<double>();
  }
  if (std::abs(glm::determinant(glm::dmat3(m))) < 1e-12) r.fail(key, "expected an invertible transform");
  return m;
}

ClipObject readClipObject(Reader r) {
  ClipObject o;
  const int sources = int(r.has("shape")) + int(r.has("mesh")) + int(r.has("labels"));
  if (sources != 1) r.fail("", "expected exactly one of shape, mesh or labels");
  if (r.has("shape")) {
    const std::string kind = r.string("shape", "");
    ClipShape s;
    try {
      s.kind = shapeKindFromName(kind);
    } catch (const std::invalid_argument& e) {
      r.fail("shape", e.what());
    }
    s.centre = r.vec3("centre", glm::dvec3(0.0));
    s.rotation = readRotation(r, "rotation");
    s.scale = r.number("scale", 1.0, 1e-6, 1e6);
    s.radius = r.number("radius", s.radius, 1e-6, 1e6);
    s.minorRadius = r.number("minor_radius", s.minorRadius, 1e-6, 1e6);
    s.halfHeight = r.number("half_height", s.halfHeight, 1e-6, 1e6);
    s.halfExtents = r.vec3("half_extents", s.halfExtents);
    for (int a = 0; a < 3; ++a)
      if (!(s.halfExtents[a] > 0)) r.fail("half_extents", "expected positive half extents");
    if (r.has("normal")) {
      const glm::dvec3 n = r.vec3("normal", glm::dvec3(0, 0, 1));
      if (glm::length(n) < 1e-12) r.fail("normal", "expected a non-zero normal");
      s.rotation = ClipShape::halfSpace(s.centre, n).rotation;
    }
    o.shape = s;
  }
  o.meshPath = r.string("mesh", "");
  if (r.has("labels")) {
    const json& v = r.raw("labels");
    if (!v.is_array() || v.empty()) r.fail("labels", "expected a non-empty array of label numbers");
    for (const auto& x : v) {
      if (!x.is_number_integer() || x.get<long long>() <= 0) r.fail("labels", "expected positive integers");
      o.labels.push_back(x.get<int>());
    }
  }
  o.transform = readTransform(r, "transform");
  o.sdfSpacingMm = r.number("sdf_spacing_mm", 0.0, 0.0, 100.0);
  r.finish();
  return o;
}

json vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

TransferFunction readTransferFunction(Reader t) {
  TransferFunction tf;
  const std::string preset = t.string("preset", "");
  if (!preset.empty()) {
    try {
      tf = TransferFunction::preset(preset);
    } catch (const std::invalid_argument& e) {
      t.fail("preset", e.what());
    }
  }
  tf.window = t.number("window", tf.window, 1e-9, 1e9);
  tf.level = t.number("level", tf.level);
  if (t.has("points")) {
    const json& pts = t.raw("points");
    if (!pts.is_array()) t.fail("points", "expected an array of [u, r, g, b, opacity]");
    tf.points.clear();
    tf.presetName.clear();
    for (size_t i = 0; i < pts.size(); ++i) {
      const json& p = pts[i];
      if (!p.is_array() || p.size() != 5) t.fail("points[" + std::to_string(i) + "]", "expected [u, r, g, b, opacity]");
      for (const auto& x : p)
        if (!x.is_number()) t.fail("points[" + std::to_string(i) + "]", "expected numbers");
      tf.points.push_back({p[0].get<double>(), {p[1].get<double>(), p[2].get<double>(), p[3].get<double>()},
                           p[4].get<double>()});
    }
  }
  try {
    tf.validate();
  } catch (const std::invalid_argument& e) {
    t.fail("", e.what());
  }
  t.finish();
  return tf;
}

}  // namespace

Scene parseScene(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(file, "json", std::string("not valid JSON: ") + e.what());
  }
  Reader top(j, file, "");
  Scene s;
  s.cameraSet = false;
  s.clip = ClipSettings{};
  s.volume = VolumeSource{};
  const int version = top.integer("incise_scene", 1, 1, 1);
  (void)version;
  if (!top.has("volume")) top.fail("volume", "missing; expected {\"path\": ...} or {\"phantom\": ...}");
  {
    Reader v = top.child("volume");
    s.volume.path = v.string("path", "");
    s.volume.phantom = v.string("phantom", "");
    s.volume.phantomSize = v.integer("phantom_size", 0, 0, 1024);
    s.volume.labelsPath = v.string("labels", "");
    s.volume.series = v.string("series", "");
    if (s.volume.path.empty() == s.volume.phantom.empty())
      v.fail("", "expected exactly one of path or phantom");
    v.finish();
  }
  if (top.has("camera")) {
    Reader c = top.child("camera");
    Camera& cam = s.camera;
    cam.target = c.vec3("target", cam.target);
    cam.distance = c.number("distance", cam.distance, 1e-3, 1e6);
    cam.azimuthDeg = c.number("azimuth", 0.0, -3600, 3600);
    cam.elevationDeg = c.number("elevation", 0.0, -90, 90);
    cam.rollDeg = c.number("roll", 0.0, -3600, 3600);
    cam.projection = c.choice("projection", Projection::Perspective,
                              {{"perspective", Projection::Perspective}, {"orthographic", Projection::Orthographic}});
    cam.fovYDeg = c.number("fov_y", cam.fovYDeg, 1.0, 170.0);
    cam.orthoHeight = c.number("ortho_height", cam.orthoHeight, 1e-3, 1e6);
    cam.nearMm = c.number("near", cam.nearMm, 1e-4, 1e6);
    cam.farMm = c.number("far", cam.farMm, 1e-3, 1e7);
    if (!(cam.farMm > cam.nearMm)) c.fail("far", "expected far > near");
    c.finish();
    s.cameraSet = true;
  }
  if (top.has("transfer_function")) {
    s.tfSet = true;
    s.tf = readTransferFunction(top.child("transfer_function"));
  }
  if (top.has("render")) {
    Reader r = top.child("render");
    RenderSettings& rs = s.render;
    rs.renderer = r.choice("renderer", RendererChoice::Auto,
                           {{"auto", RendererChoice::Auto}, {"ray", RendererChoice::Ray}, {"slice", RendererChoice::Slice}});
    rs.width = r.integer("width", rs.width, 1, 16384);
    rs.height = r.integer("height", rs.height, 1, 16384);
    rs.stepMm = r.number("step_mm", rs.stepMm, 1e-3, 100.0);
    rs.background = r.vec3("background", rs.background);
    rs.earlyTermination = r.number("early_termination", rs.earlyTermination, 0.0, 1.0);
    rs.floatOutput = r.boolean("float_output", rs.floatOutput);
    rs.referenceStepMm = r.number("reference_step_mm", rs.referenceStepMm, 0.0, 100.0);
    r.finish();
  }
  if (top.has("clip")) {
    Reader c = top.child("clip");
    try {
      s.clip.technique = clipTechniqueFromName(c.string("technique", "none"));
    } catch (const std::invalid_argument& e) {
      c.fail("technique", e.what());
    }
    s.clip.mode = c.choice("mode", ClipMode::Cut, {{"probe", ClipMode::Probe}, {"cut", ClipMode::Cut}});
    s.clip.combine = c.choice("combine", ClipCombine::Union,
                              {{"union", ClipCombine::Union}, {"intersection", ClipCombine::Intersection}});
    s.clip.maxPeelLayers = c.integer("max_peel_layers", s.clip.maxPeelLayers, 2, 64);
    s.clip.fadeWidthMm = c.number("fade_width_mm", 0.0, 0.0, 1000.0);
    s.clip.explodeOffsetMm = c.vec3("explode_offset_mm", glm::dvec3(0.0));
    if (c.has("objects")) {
      const json& objs = c.raw("objects");
      if (!objs.is_array()) c.fail("objects", "expected an array");
      for (size_t i = 0; i < objs.size(); ++i)
        s.clip.objects.push_back(readClipObject(Reader(objs[i], file, c.join("objects[" + std::to_string(i) + "]"))));
    }
    if (s.clip.technique != ClipTechnique::None && s.clip.objects.empty())
      c.fail("objects", "a clip technique is set but no clip object is given");
    c.finish();
  }
  if (top.has("shading")) {
    Reader h = top.child("shading");
    Shading& sh = s.shading;
    sh.enabled = h.boolean("enabled", true);
    sh.ambient = h.number("ambient", sh.ambient, 0, 10);
    sh.diffuse = h.number("diffuse", sh.diffuse, 0, 10);
    sh.specular = h.number("specular", sh.specular, 0, 10);
    sh.shininess = h.number("shininess", sh.shininess, 1, 1024);
    sh.precomputedGradients = h.boolean("precomputed_gradients", sh.precomputedGradients);
    sh.gradientOpacityModulation = h.boolean("gradient_opacity_modulation", sh.gradientOpacityModulation);
    sh.gradientOpacityScaleMm = h.number("gradient_opacity_scale_mm", sh.gradientOpacityScaleMm, 1e-3, 1e4);
    sh.clipSurface = h.choice("clip_surface", ClipSurfaceModel::None,
                              {{"none", ClipSurfaceModel::None}, {"skin", ClipSurfaceModel::Skin},
                               {"impregnation", ClipSurfaceModel::Impregnation}, {"surface", ClipSurfaceModel::Surface}});
    sh.weight = h.choice("weight", WeightFunction::Step,
                         {{"step", WeightFunction::Step}, {"linear", WeightFunction::Linear}, {"smooth", WeightFunction::Smooth}});
    sh.layerThicknessMm = h.number("layer_thickness_mm", sh.layerThicknessMm, 1e-3, 100);
    sh.markClipSurface = h.boolean("mark_clip_surface", sh.markClipSurface);
    if (h.has("lights")) {
      const json& ls = h.raw("lights");
      if (!ls.is_array()) h.fail("lights", "expected an array");
      sh.lights.clear();
      for (size_t i = 0; i < ls.size(); ++i) {
        Reader l(ls[i], file, h.join("lights[" + std::to_string(i) + "]"));
        Light light;
        light.headlight = l.boolean("headlight", !l.has("direction"));
        light.direction = l.vec3("direction", light.direction);
        if (glm::length(light.direction) < 1e-12) l.fail("direction", "expected a non-zero direction");
        light.direction = glm::normalize(light.direction);
        light.colour = l.vec3("colour", light.colour);
        l.finish();
        sh.lights.push_back(light);
      }
    }
    if (sh.enabled && sh.lights.empty()) sh.lights.push_back(Light{});
    h.finish();
  }
  s.smoothSegmentBoundaries = top.boolean("smooth_segment_boundaries", false);
  if (top.has("segments")) {
    const json& segs = top.raw("segments");
    if (!segs.is_array()) top.fail("segments", "expected an array of segment styles");
    for (size_t i = 0; i < segs.size(); ++i) {
      Reader g(segs[i], file, "segments[" + std::to_string(i) + "]");
      SegmentStyle st;
      st.label = g.integer("label", 0, 1, 1 << 30);
      if (!g.has("label")) g.fail("label", "missing; expected the segment's label number");
      st.visibility = g.choice("visibility", SegmentVisibility::Shown,
                               {{"shown", SegmentVisibility::Shown}, {"clipped", SegmentVisibility::Clipped},
                                {"ghosted", SegmentVisibility::Ghosted}});
      st.ghostOpacity = g.number("ghost_opacity", st.ghostOpacity, 0.0, 1.0);
      if (g.has("colour")) {
        st.colour = g.vec3("colour", glm::dvec3(1.0));
        for (int c = 0; c < 3; ++c)
          if (!((*st.colour)[c] >= 0.0 && (*st.colour)[c] <= 1.0)) g.fail("colour", "expected components in [0,1]");
      }
      if (g.has("tf_preset")) {
        try {
          st.tf = TransferFunction::preset(g.string("tf_preset", ""));
        } catch (const std::invalid_argument& e) {
          g.fail("tf_preset", e.what());
        }
      }
      g.finish();
      if (s.styleOf(st.label)) g.fail("label", "segment " + std::to_string(st.label) + " is styled twice");
      s.segments.push_back(st);
    }
  }
  top.finish();
  return s;
}

Scene readSceneFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  Scene s = parseScene(ss.str(), path.string());
  // Relative data paths are relative to the scene file's folder.
  auto resolve = [&](std::string& p) {
    if (!p.empty() && std::filesystem::path(p).is_relative()) p = (path.parent_path() / p).lexically_normal().string();
  };
  resolve(s.volume.path);
  resolve(s.volume.labelsPath);
  for (auto& o : s.clip.objects) resolve(o.meshPath);
  return s;
}

std::string sceneToJson(const Scene& s) {
  json j;
  j["incise_scene"] = 1;
  json v;
  if (!s.volume.path.empty()) v["path"] = s.volume.path;
  else v["phantom"] = s.volume.phantom;
  if (s.volume.phantomSize) v["phantom_size"] = s.volume.phantomSize;
  if (!s.volume.labelsPath.empty()) v["labels"] = s.volume.labelsPath;
  if (!s.volume.series.empty()) v["series"] = s.volume.series;
  j["volume"] = v;
  const Camera& c = s.camera;
  j["camera"] = {{"target", vec(c.target)}, {"distance", c.distance}, {"azimuth", c.azimuthDeg},
                 {"elevation", c.elevationDeg}, {"roll", c.rollDeg},
                 {"projection", c.projection == Projection::Perspective ? "perspective" : "orthographic"},
                 {"fov_y", c.fovYDeg}, {"ortho_height", c.orthoHeight}, {"near", c.nearMm}, {"far", c.farMm}};
  json pts = json::array();
  for (const auto& p : s.tf.points) pts.push_back({p.u, p.colour.r, p.colour.g, p.colour.b, p.opacity});
  j["transfer_function"] = {{"window", s.tf.window}, {"level", s.tf.level}, {"points", pts}};
  const RenderSettings& r = s.render;
  static const char* renderers[] = {"auto", "ray", "slice"};
  j["render"] = {{"renderer", renderers[int(r.renderer)]}, {"width", r.width}, {"height", r.height}, {"step_mm", r.stepMm}, {"background", vec(r.background)},
                 {"early_termination", r.earlyTermination}, {"float_output", r.floatOutput},
                 {"reference_step_mm", r.referenceStepMm}};
  json objs = json::array();
  for (const auto& o : s.clip.objects) {
    json jo;
    if (o.shape) {
      const ClipShape& sh = *o.shape;
      jo["shape"] = shapeKindName(sh.kind);
      jo["centre"] = vec(sh.centre);
      json rot = json::array();
      for (int i = 0; i < 9; ++i) rot.push_back(sh.rotation[i / 3][i % 3]);
      jo["rotation"] = rot;
      jo["scale"] = sh.scale;
      jo["radius"] = sh.radius;
      jo["minor_radius"] = sh.minorRadius;
      jo["half_height"] = sh.halfHeight;
      jo["half_extents"] = vec(sh.halfExtents);
    }
    if (!o.meshPath.empty()) jo["mesh"] = o.meshPath;
    if (!o.labels.empty()) jo["labels"] = o.labels;
    json tr = json::array();
    for (int i = 0; i < 16; ++i) tr.push_back(o.transform[i / 4][i % 4]);
    jo["transform"] = tr;
    if (o.sdfSpacingMm > 0) jo["sdf_spacing_mm"] = o.sdfSpacingMm;
    objs.push_back(jo);
  }
  j["clip"] = {{"technique", clipTechniqueName(s.clip.technique)},
               {"mode", s.clip.mode == ClipMode::Probe ? "probe" : "cut"},
               {"combine", s.clip.combine == ClipCombine::Union ? "union" : "intersection"},
               {"max_peel_layers", s.clip.maxPeelLayers},
               {"fade_width_mm", s.clip.fadeWidthMm},
               {"explode_offset_mm", vec(s.clip.explodeOffsetMm)},
               {"objects", objs}};
  const Shading& sh = s.shading;
  static const char* surf[] = {"none", "skin", "impregnation", "surface"};
  static const char* wf[] = {"step", "linear", "smooth"};
  json lights = json::array();
  for (const auto& l : sh.lights)
    lights.push_back({{"headlight", l.headlight}, {"direction", vec(l.direction)}, {"colour", vec(l.colour)}});
  j["shading"] = {{"enabled", sh.enabled}, {"ambient", sh.ambient}, {"diffuse", sh.diffuse},
                  {"specular", sh.specular}, {"shininess", sh.shininess},
                  {"precomputed_gradients", sh.precomputedGradients},
                  {"gradient_opacity_modulation", sh.gradientOpacityModulation},
                  {"gradient_opacity_scale_mm", sh.gradientOpacityScaleMm},
                  {"clip_surface", surf[int(sh.clipSurface)]}, {"weight", wf[int(sh.weight)]},
                  {"layer_thickness_mm", sh.layerThicknessMm}, {"mark_clip_surface", sh.markClipSurface},
                  {"lights", lights}};
  json segs = json::array();
  static const char* vis[] = {"shown", "clipped", "ghosted"};
  for (const auto& st : s.segments) {
    json g = {{"label", st.label}, {"visibility", vis[int(st.visibility)]}, {"ghost_opacity", st.ghostOpacity}};
    if (st.colour) g["colour"] = vec(*st.colour);
    if (st.tf) g["tf_preset"] = st.tf->presetName;
    segs.push_back(g);
  }
  j["segments"] = segs;
  j["smooth_segment_boundaries"] = s.smoothSegmentBoundaries;
  return j.dump(2) + "\n";
}

TransferFunction readTransferFunctionFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the transfer-function file");
  std::stringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw InputError(path.string(), "json", std::string("not valid JSON: ") + e.what());
  }
  return readTransferFunction(Reader(j, path.string(), ""));
}

void writeSceneFile(const std::filesystem::path& path, const Scene& scene) {
  const std::string s = sceneToJson(scene);
  writeFileAtomically(path, std::vector<uint8_t>(s.begin(), s.end()));
}

}  // namespace incise
