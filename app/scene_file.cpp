#include "app/scene_file.h"

#include <algorithm>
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
    if (!(d >= lo && d <= hi)) fail(key, "expected a value in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(d));
    return d;
  }
  int integer(const std::string& key, int def, int lo, int hi) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_number_integer()) fail(key, "expected an integer, got " + v.dump());
    const long long d = v.get<long long>();
    if (d < lo || d > hi)
      fail(key,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(d));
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
  // An enum by its name table (render/scene.h).
  template <class E>
  E choice(const std::string& key, E def) {
    if (!has(key)) return def;
    const std::string s = string(key, "");
    try {
      return enumFromName<E>(s);
    } catch (const std::invalid_argument& e) {
      fail(key, e.what());
    }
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
      tf.points.push_back(
          {p[0].get<double>(), {p[1].get<double>(), p[2].get<double>(), p[3].get<double>()}, p[4].get<double>()});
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

void readVolume(Reader v, Scene& s) {
  s.volume.path = v.string("path", "");
  s.volume.phantom = v.string("phantom", "");
  s.volume.phantomSize = v.integer("phantom_size", 0, 0, 1024);
  s.volume.labelsPath = v.string("labels", "");
  s.volume.series = v.string("series", "");
  if (s.volume.path.empty() == s.volume.phantom.empty()) v.fail("", "expected exactly one of path or phantom");
  v.finish();
}

// Fields left out are framed on load (Scene::cameraGiven).
void readCamera(Reader c, Scene& s) {
  Camera& cam = s.camera;
  CameraFieldsGiven& given = s.cameraGiven;
  given.target = c.has("target");
  given.distance = c.has("distance");
  given.orthoHeight = c.has("ortho_height");
  given.nearFar = c.has("near") || c.has("far");
  cam.target = c.vec3("target", cam.target);
  cam.distance = c.number("distance", cam.distance, 1e-3, 1e6);
  cam.azimuthDeg = c.number("azimuth", 0.0, -3600, 3600);
  cam.elevationDeg = c.number("elevation", 0.0, -90, 90);
  cam.rollDeg = c.number("roll", 0.0, -3600, 3600);
  cam.projection = c.choice("projection", Projection::Perspective);
  cam.fovYDeg = c.number("fov_y", cam.fovYDeg, 1.0, 170.0);
  cam.orthoHeight = c.number("ortho_height", cam.orthoHeight, 1e-3, 1e6);
  cam.nearMm = c.number("near", cam.nearMm, 1e-4, 1e6);
  cam.farMm = c.number("far", cam.farMm, 1e-3, 1e7);
  if (given.nearFar && !(cam.farMm > cam.nearMm)) c.fail("far", "expected far > near");
  c.finish();
  s.cameraSet = true;
}

void readRender(Reader r, RenderSettings& rs) {
  rs.renderer = r.choice("renderer", RendererChoice::Auto);
  rs.width = r.integer("width", rs.width, 1, 16384);
  rs.height = r.integer("height", rs.height, 1, 16384);
  rs.stepMm = r.number("step_mm", rs.stepMm, 1e-3, 100.0);
  rs.background = r.vec3("background", rs.background);
  rs.earlyTermination = r.number("early_termination", rs.earlyTermination, 0.0, 1.0);
  rs.floatOutput = r.boolean("float_output", rs.floatOutput);
  rs.referenceStepMm = r.number("reference_step_mm", rs.referenceStepMm, 0.0, 100.0);
  rs.reference = r.choice("reference", ReferenceMode::Exact);
  rs.transparentBackground = r.boolean("transparent_background", rs.transparentBackground);
  rs.bitDepth = r.integer("bit_depth", rs.bitDepth, 8, 16);
  if (rs.bitDepth != 8 && rs.bitDepth != 16)
    r.fail("bit_depth", "expected 8 or 16, got " + std::to_string(rs.bitDepth));
  rs.samples = r.integer("samples", rs.samples, 1, 8);
  if (std::max(rs.width, rs.height) * rs.samples > 16384)
    r.fail("samples", "the supersampled image (size x samples) must stay within 16384 pixels a side");
  r.finish();
}

void readClip(Reader c, ClipSettings& clip) {
  try {
    clip.technique = clipTechniqueFromName(c.string("technique", "none"));
  } catch (const std::invalid_argument& e) {
    c.fail("technique", e.what());
  }
  clip.mode = c.choice("mode", ClipMode::Cut);
  clip.combine = c.choice("combine", ClipCombine::Union);
  clip.maxPeelLayers = c.integer("max_peel_layers", clip.maxPeelLayers, 2, 64);
  clip.fadeWidthMm = c.number("fade_width_mm", 0.0, 0.0, 1000.0);
  clip.explodeOffsetMm = c.vec3("explode_offset_mm", glm::dvec3(0.0));
  if (c.has("objects")) {
    const json& objs = c.raw("objects");
    if (!objs.is_array()) c.fail("objects", "expected an array");
    for (size_t i = 0; i < objs.size(); ++i)
      clip.objects.push_back(readClipObject(Reader(objs[i], c.file(), c.join("objects[" + std::to_string(i) + "]"))));
  }
  if (clip.technique != ClipTechnique::None && clip.objects.empty())
    c.fail("objects", "a clip technique is set but no clip object is given");
  c.finish();
}

Light readLight(Reader l) {
  Light light;
  light.headlight = l.boolean("headlight", !l.has("direction"));
  light.direction = l.vec3("direction", light.direction);
  if (glm::length(light.direction) < 1e-12) l.fail("direction", "expected a non-zero direction");
  light.direction = glm::normalize(light.direction);
  light.colour = l.vec3("colour", light.colour);
  l.finish();
  return light;
}

void readShading(Reader h, Shading& sh) {
  sh.enabled = h.boolean("enabled", true);
  sh.ambient = h.number("ambient", sh.ambient, 0, 10);
  sh.diffuse = h.number("diffuse", sh.diffuse, 0, 10);
  sh.specular = h.number("specular", sh.specular, 0, 10);
  sh.shininess = h.number("shininess", sh.shininess, 1, 1024);
  sh.precomputedGradients = h.boolean("precomputed_gradients", sh.precomputedGradients);
  sh.gradientOpacityModulation = h.boolean("gradient_opacity_modulation", sh.gradientOpacityModulation);
  sh.gradientOpacityScaleMm = h.number("gradient_opacity_scale_mm", sh.gradientOpacityScaleMm, 1e-3, 1e4);
  sh.clipSurface = h.choice("clip_surface", ClipSurfaceModel::None);
  sh.weight = h.choice("weight", WeightFunction::Step);
  sh.layerThicknessMm = h.number("layer_thickness_mm", sh.layerThicknessMm, 1e-3, 100);
  sh.markClipSurface = h.boolean("mark_clip_surface", sh.markClipSurface);
  if (h.has("lights")) {
    const json& ls = h.raw("lights");
    if (!ls.is_array()) h.fail("lights", "expected an array");
    sh.lights.clear();
    for (size_t i = 0; i < ls.size(); ++i)
      sh.lights.push_back(readLight(Reader(ls[i], h.file(), h.join("lights[" + std::to_string(i) + "]"))));
  }
  if (sh.enabled && sh.lights.empty()) sh.lights.push_back(Light{});
  h.finish();
}

SegmentStyle readSegmentStyle(Reader g) {
  SegmentStyle st;
  st.label = g.integer("label", 0, 1, 1 << 30);
  if (!g.has("label")) g.fail("label", "missing; expected the segment's label number");
  st.visibility = g.choice("visibility", SegmentVisibility::Shown);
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
  return st;
}

void readSegments(Reader& top, Scene& s) {
  const json& segs = top.raw("segments");
  if (!segs.is_array()) top.fail("segments", "expected an array of segment styles");
  for (size_t i = 0; i < segs.size(); ++i) {
    const std::string path = "segments[" + std::to_string(i) + "]";
    const SegmentStyle st = readSegmentStyle(Reader(segs[i], top.file(), path));
    if (s.styleOf(st.label))
      throw InputError(top.file(), path + ".label", "segment " + std::to_string(st.label) + " is styled twice");
    s.segments.push_back(st);
  }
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
  top.integer("incise_scene", 1, 1, 1);  // the format version
  if (!top.has("volume")) top.fail("volume", "missing; expected {\"path\": ...} or {\"phantom\": ...}");
  readVolume(top.child("volume"), s);
  if (top.has("camera")) readCamera(top.child("camera"), s);
  if (top.has("transfer_function")) {
    s.tfSet = true;
    s.tf = readTransferFunction(top.child("transfer_function"));
  }
  if (top.has("render")) readRender(top.child("render"), s.render);
  if (top.has("clip")) readClip(top.child("clip"), s.clip);
  if (top.has("shading")) readShading(top.child("shading"), s.shading);
  s.smoothSegmentBoundaries = top.boolean("smooth_segment_boundaries", false);
  if (top.has("segments")) readSegments(top, s);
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

namespace {

json volumeJson(const VolumeSource& vs) {
  json v;
  if (!vs.path.empty())
    v["path"] = vs.path;
  else
    v["phantom"] = vs.phantom;
  if (vs.phantomSize) v["phantom_size"] = vs.phantomSize;
  if (!vs.labelsPath.empty()) v["labels"] = vs.labelsPath;
  if (!vs.series.empty()) v["series"] = vs.series;
  return v;
}

json cameraJson(const Camera& c) {
  return {{"target", vec(c.target)}, {"distance", c.distance},
          {"azimuth", c.azimuthDeg}, {"elevation", c.elevationDeg},
          {"roll", c.rollDeg},       {"projection", enumName(c.projection)},
          {"fov_y", c.fovYDeg},      {"ortho_height", c.orthoHeight},
          {"near", c.nearMm},        {"far", c.farMm}};
}

json transferFunctionJson(const TransferFunction& tf) {
  json pts = json::array();
  for (const auto& p : tf.points) pts.push_back({p.u, p.colour.r, p.colour.g, p.colour.b, p.opacity});
  return {{"window", tf.window}, {"level", tf.level}, {"points", pts}};
}

json renderJson(const RenderSettings& r) {
  json j = {{"renderer", enumName(r.renderer)},
            {"width", r.width},
            {"height", r.height},
            {"step_mm", r.stepMm},
            {"background", vec(r.background)},
            {"early_termination", r.earlyTermination},
            {"float_output", r.floatOutput},
            {"reference_step_mm", r.referenceStepMm}};
  // The illustration outputs only when asked for, so earlier scenes save as they did.
  if (r.transparentBackground) j["transparent_background"] = true;
  if (r.bitDepth != 8) j["bit_depth"] = r.bitDepth;
  if (r.samples != 1) j["samples"] = r.samples;
  if (r.reference != ReferenceMode::Exact) j["reference"] = enumName(r.reference);
  return j;
}

json clipObjectJson(const ClipObject& o) {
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
  return jo;
}

json clipJson(const ClipSettings& c) {
  json objs = json::array();
  for (const auto& o : c.objects) objs.push_back(clipObjectJson(o));
  return {{"technique", enumName(c.technique)},
          {"mode", enumName(c.mode)},
          {"combine", enumName(c.combine)},
          {"max_peel_layers", c.maxPeelLayers},
          {"fade_width_mm", c.fadeWidthMm},
          {"explode_offset_mm", vec(c.explodeOffsetMm)},
          {"objects", objs}};
}

json shadingJson(const Shading& sh) {
  json lights = json::array();
  for (const auto& l : sh.lights)
    lights.push_back({{"headlight", l.headlight}, {"direction", vec(l.direction)}, {"colour", vec(l.colour)}});
  return {{"enabled", sh.enabled},
          {"ambient", sh.ambient},
          {"diffuse", sh.diffuse},
          {"specular", sh.specular},
          {"shininess", sh.shininess},
          {"precomputed_gradients", sh.precomputedGradients},
          {"gradient_opacity_modulation", sh.gradientOpacityModulation},
          {"gradient_opacity_scale_mm", sh.gradientOpacityScaleMm},
          {"clip_surface", enumName(sh.clipSurface)},
          {"weight", enumName(sh.weight)},
          {"layer_thickness_mm", sh.layerThicknessMm},
          {"mark_clip_surface", sh.markClipSurface},
          {"lights", lights}};
}

json segmentsJson(const std::vector<SegmentStyle>& styles) {
  json segs = json::array();
  for (const auto& st : styles) {
    json g = {{"label", st.label}, {"visibility", enumName(st.visibility)}, {"ghost_opacity", st.ghostOpacity}};
    if (st.colour) g["colour"] = vec(*st.colour);
    if (st.tf) g["tf_preset"] = st.tf->presetName;
    segs.push_back(g);
  }
  return segs;
}

}  // namespace

std::string sceneToJson(const Scene& s) {
  json j;
  j["incise_scene"] = 1;
  j["volume"] = volumeJson(s.volume);
  j["camera"] = cameraJson(s.camera);
  j["transfer_function"] = transferFunctionJson(s.tf);
  j["render"] = renderJson(s.render);
  j["clip"] = clipJson(s.clip);
  j["shading"] = shadingJson(s.shading);
  j["segments"] = segmentsJson(s.segments);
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
