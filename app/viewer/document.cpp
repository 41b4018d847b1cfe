#include "app/viewer/document.h"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstdio>

#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>

#include "app/scene_file.h"
#include "io/mesh_files.h"

namespace incise::viewer {

namespace {

std::string cutJson(const CutState& c) {
  Scene s;
  s.clip = c.clip;
  s.segments = c.segments;
  s.shading = c.shading;
  return sceneToJson(s) + (c.keyhole ? "|keyhole " : "|") + (c.keyholeCone ? "cone " : "") +
         std::to_string(c.keyholeRadiusMm);
}

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

glm::dmat3 frameWithZ(const glm::dvec3& z) {
  const glm::dvec3 a = std::abs(z.z) < 0.9 ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0);
  const glm::dvec3 x = glm::normalize(glm::cross(a, z));
  return glm::dmat3(x, glm::cross(z, x), z);
}

}  // namespace

bool sameCut(const CutState& a, const CutState& b) { return cutJson(a) == cutJson(b); }

void EditHistory::push(const CutState& before) {
  undo_.push_back(before);
  if (undo_.size() > limit_) undo_.erase(undo_.begin());
  redo_.clear();
}

std::optional<CutState> EditHistory::undo(const CutState& current) {
  if (undo_.empty()) return std::nullopt;
  CutState s = undo_.back();
  undo_.pop_back();
  redo_.push_back(current);
  return s;
}

std::optional<CutState> EditHistory::redo(const CutState& current) {
  if (redo_.empty()) return std::nullopt;
  CutState s = redo_.back();
  redo_.pop_back();
  undo_.push_back(current);
  return s;
}

std::string caseKey(const VolumeSource& v) {
  if (!v.phantom.empty()) return "phantom:" + v.phantom + ":" + std::to_string(v.phantomSize);
  auto abs = [](const std::string& p) {
    if (p.empty()) return std::string();
    std::error_code ec;
    auto c = std::filesystem::weakly_canonical(std::filesystem::absolute(p), ec);
    return (ec ? std::filesystem::absolute(p) : c).string();
  };
  return "file:" + abs(v.path) + "|labels:" + abs(v.labelsPath) + "|series:" + v.series;
}

std::filesystem::path autosaveDirectory() {
  if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x) return std::filesystem::path(x) / "incise" / "autosave";
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::filesystem::path(h) / ".local" / "state" / "incise" / "autosave";
  return std::filesystem::temp_directory_path() / "incise-state" / "autosave";
}

std::filesystem::path autosavePath(const VolumeSource& source, const std::filesystem::path& directory) {
  std::string name = source.phantom.empty() ? std::filesystem::path(source.path).filename().string() : source.phantom;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  if (name.empty()) name = "case";
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a(caseKey(source))));
  return directory / (name + "-" + hash + ".scene.json");
}

Scene Document::effectiveScene() const {
  Scene s = scene_;
  if (!keyholeActive() || !keyholeProblem().empty()) return s;
  const glm::dvec3 dir = glm::normalize(*keyholeHit_ - *keyholeEye_);
  ClipObject o;
  ClipTechnique technique = ClipTechnique::Analytic;
  if (keyholeCone_) {
    o.meshPath = coneMesh_.string();
    o.transform = keyholeConePose(*keyholeEye_, *keyholeHit_, keyholeRadius_);
    technique = ClipTechnique::RayDepth;
  } else {
    constexpr double kHalfLength = 2000.0;  // reaches past the eye; shape fixed, only the pose moves
    o.shape = ClipShape::cylinder(glm::dvec3(0.0), keyholeRadius_, kHalfLength);
    glm::dmat4 m(frameWithZ(-dir));
    m[3] = glm::dvec4(*keyholeHit_ - dir * kHalfLength, 1.0);
    o.transform = m;
  }
  if (s.clip.objects.empty()) {
    s.clip.technique = technique;
    s.clip.mode = ClipMode::Cut;
  }
  s.clip.objects.push_back(o);
  return s;
}

std::string Document::keyholeProblem() const {
  if (!keyhole_) return "";
  if (keyholeCone_ && coneMesh_.empty()) return "the keyhole cone has no mesh file (it could not be written)";
  const ClipSettings& c = scene_.clip;
  if (c.objects.empty()) return "";
  if (c.mode != ClipMode::Cut || c.combine != ClipCombine::Union)
    return "the keyhole cuts: switch the clip object to cut (V) to combine them";
  if (c.technique == ClipTechnique::RayDepth || (!keyholeCone_ && c.technique == ClipTechnique::Analytic)) return "";
  return std::string(keyholeCone_ ? "the keyhole cone needs ray-depth clipping, not "
                                  : "the keyhole needs analytic or ray-depth clipping, not ") +
         clipTechniqueName(c.technique) + " (T switches)";
}

TriangleMesh keyholeConeMesh(int segments) {
  segments = std::max(8, segments);
  TriangleMesh m;
  m.vertices.push_back({0.0, 0.0, 0.0});  // apex
  m.vertices.push_back({0.0, 0.0, 1.0});  // base centre
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * i / segments;
    m.vertices.push_back({std::cos(a), std::sin(a), 1.0});
  }
  for (int i = 0; i < segments; ++i) {
    const uint32_t p = uint32_t(2 + i), q = uint32_t(2 + (i + 1) % segments);
    m.triangles.push_back({0, q, p});  // side: normal away from the axis
    m.triangles.push_back({1, p, q});  // base: normal +z
  }
  return m;
}

std::filesystem::path writeKeyholeConeMesh(const std::filesystem::path& directory) {
  const std::filesystem::path path = directory / "keyhole-cone.obj";
  if (std::filesystem::exists(path)) return path;
  std::filesystem::create_directories(directory);
  const std::filesystem::path tmp = directory / ("keyhole-cone.tmp" + std::to_string(::getpid()) + ".obj");
  writeMeshFile(tmp, keyholeConeMesh());
  std::filesystem::rename(tmp, path);
  return path;
}

glm::dmat4 keyholeConePose(const glm::dvec3& eye, const glm::dvec3& hit, double radiusMm) {
  const glm::dvec3 axis = hit - eye;
  const double toHit = std::max(1e-6, glm::length(axis));
  const glm::dvec3 dir = axis / toHit;
  // The apex sits a twentieth of the way behind the eye, so the eye is strictly inside the
  // cone (seen from the apex itself every side face would be edge-on).
  const double back = 0.05 * toHit, length = toHit + back;
  const glm::dmat3 f = frameWithZ(dir);
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(f[0] * radiusMm, 0.0);
  m[1] = glm::dvec4(f[1] * radiusMm, 0.0);
  m[2] = glm::dvec4(f[2] * length, 0.0);
  m[3] = glm::dvec4(eye - back * dir, 1.0);
  return m;
}

void Document::setKeyholeRay(const glm::dvec3& eye, const glm::dvec3& hit) {
  keyholeEye_ = eye;
  keyholeHit_ = hit;
  ++revision_;
}

CutState Document::cutState() const {
  CutState c;
  c.clip = scene_.clip;
  c.segments = scene_.segments;
  c.shading = scene_.shading;
  c.keyhole = keyhole_;
  c.keyholeRadiusMm = keyholeRadius_;
  c.keyholeCone = keyholeCone_;
  return c;
}

void Document::setCutState(const CutState& c) {
  scene_.clip = c.clip;
  scene_.segments = c.segments;
  scene_.shading = c.shading;
  keyhole_ = c.keyhole;
  keyholeRadius_ = c.keyholeRadiusMm;
  keyholeCone_ = c.keyholeCone;
  ++revision_;
}

void Document::beginEdit() {
  if (!before_) before_ = cutState();
}

void Document::commitEdit() {
  if (!before_) return;
  if (!sameCut(*before_, cutState())) history_.push(*before_);
  before_.reset();
  ++revision_;
}

bool Document::undo() {
  before_.reset();
  auto s = history_.undo(cutState());
  if (!s) return false;
  setCutState(*s);
  return true;
}

bool Document::redo() {
  before_.reset();
  auto s = history_.redo(cutState());
  if (!s) return false;
  setCutState(*s);
  return true;
}

SegmentVisibility Document::visibilityOf(int label) const {
  const SegmentStyle* st = scene_.styleOf(label);
  return st ? st->visibility : SegmentVisibility::Shown;
}

void Document::setVisibility(int label, SegmentVisibility v) {
  auto& segs = scene_.segments;
  auto it = std::find_if(segs.begin(), segs.end(), [&](const SegmentStyle& s) { return s.label == label; });
  if (it == segs.end()) {
    if (v == SegmentVisibility::Shown) return;
    SegmentStyle st;
    st.label = label;
    st.visibility = v;
    segs.push_back(st);
  } else if (v == SegmentVisibility::Shown && !it->colour && !it->tf) {
    segs.erase(it);
  } else {
    it->visibility = v;
  }
  ++revision_;
}

void Document::cycleVisibility(int label) {
  switch (visibilityOf(label)) {
    case SegmentVisibility::Shown:
      setVisibility(label, SegmentVisibility::Ghosted);
      break;
    case SegmentVisibility::Ghosted:
      setVisibility(label, SegmentVisibility::Clipped);
      break;
    case SegmentVisibility::Clipped:
      setVisibility(label, SegmentVisibility::Shown);
      break;
  }
}

void Document::clipWithSegments(const std::vector<int>& labels, ClipMode mode, ClipTechnique t) {
  ClipObject o;
  o.labels = labels;
  std::sort(o.labels.begin(), o.labels.end());
  scene_.clip.objects = {o};
  scene_.clip.mode = mode;
  scene_.clip.technique = t;
  ++revision_;
}

void Document::clipWithShape(ShapeKind kind, const glm::dvec3& centre, double size, const glm::dmat3& rotation,
                             ClipTechnique t) {
  // The shape sits at `centre` in its own parameters and the pose starts as the identity:
  // voxel techniques voxelize the unposed shape over the data's grid.
  ClipShape s;
  switch (kind) {
    case ShapeKind::Sphere:
      s = ClipShape::sphere(centre, 0.5 * size);
      break;
    case ShapeKind::Box:
      s = ClipShape::box(centre, glm::dvec3(0.35 * size), rotation);
      break;
    case ShapeKind::Cylinder:
      s = ClipShape::cylinder(centre, 0.3 * size, 0.6 * size, rotation);
      break;
    case ShapeKind::HalfSpace:
      s = ClipShape::halfSpace(centre, rotation[2]);
      break;
    case ShapeKind::Torus:
      s = ClipShape::torus(centre, 0.4 * size, 0.12 * size, rotation);
      break;
  }
  ClipObject o;
  o.shape = s;
  scene_.clip.objects = {o};
  scene_.clip.technique = t;
  ++revision_;
}

void Document::clipWithMesh(const std::string& path, ClipTechnique t) {
  ClipObject o;
  o.meshPath = path;
  scene_.clip.objects = {o};
  scene_.clip.technique = t;
  ++revision_;
}

glm::dvec3 segmentCentroid(const VolumeData& data, const std::vector<int>& labels) {
  if (!data.labels || labels.empty()) return data.grid.centre();
  glm::dvec3 sum(0.0);
  size_t n = 0;
  const Grid& g = data.grid;
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const int l = data.labels->labels[g.linearIndex(i, j, k)];
        if (l != 0 && std::find(labels.begin(), labels.end(), l) != labels.end()) {
          sum += glm::dvec3(i, j, k);
          ++n;
        }
      }
  return n ? g.toWorld(sum / double(n)) : g.centre();
}

glm::dvec3 Document::objectCentre(size_t i, const VolumeData& data) const {
  if (i >= scene_.clip.objects.size()) return data.grid.centre();
  const ClipObject& o = scene_.clip.objects[i];
  glm::dvec3 local(0.0);
  if (o.shape) {
    local = o.shape->centre;
  } else if (!o.labels.empty()) {
    auto it = centroidCache_.find(o.labels);
    if (it == centroidCache_.end()) it = centroidCache_.emplace(o.labels, segmentCentroid(data, o.labels)).first;
    local = it->second;
  } else {
    local = data.grid.centre();
  }
  return glm::dvec3(o.transform * glm::dvec4(local, 1.0));
}

void Document::translateObject(size_t i, const glm::dvec3& delta) {
  if (i >= scene_.clip.objects.size()) return;
  auto& m = scene_.clip.objects[i].transform;
  m = glm::translate(glm::dmat4(1.0), delta) * m;
  ++revision_;
}

void Document::rotateObject(size_t i, const glm::dmat3& r, const glm::dvec3& c) {
  if (i >= scene_.clip.objects.size()) return;
  auto& m = scene_.clip.objects[i].transform;
  m = glm::translate(glm::dmat4(1.0), c) * glm::dmat4(r) * glm::translate(glm::dmat4(1.0), -c) * m;
  ++revision_;
}

void Document::scaleObject(size_t i, double f, const glm::dvec3& c) {
  if (i >= scene_.clip.objects.size() || !(f > 0.0)) return;
  auto& m = scene_.clip.objects[i].transform;
  m = glm::translate(glm::dmat4(1.0), c) * glm::scale(glm::dmat4(1.0), glm::dvec3(f)) *
      glm::translate(glm::dmat4(1.0), -c) * m;
  ++revision_;
}

std::vector<ClipTechnique> Document::techniquesFor() const {
  const auto& objs = scene_.clip.objects;
  if (objs.empty()) return {ClipTechnique::None};
  const bool allShapes = std::all_of(objs.begin(), objs.end(), [](const ClipObject& o) { return o.shape.has_value(); });
  std::vector<ClipTechnique> out;
  if (allShapes) out.push_back(ClipTechnique::Analytic);
  for (ClipTechnique t : {ClipTechnique::RayDepth, ClipTechnique::VoxelDistance, ClipTechnique::VoxelBinary,
                          ClipTechnique::SingleBoundary, ClipTechnique::TwoPass, ClipTechnique::DepthShift,
                          ClipTechnique::InverseZ, ClipTechnique::ShadowTest, ClipTechnique::Multipass})
    out.push_back(t);
  return out;
}

}  // namespace incise::viewer

namespace incise::viewer {
ClipShape posedShape(const ClipObject& o) {
  ClipShape s = *o.shape;
  const glm::dmat3 a(o.transform);
  const double scale = std::cbrt(std::abs(glm::determinant(a)));
  if (!(scale > 0.0)) return s;
  s.centre = glm::dvec3(o.transform * glm::dvec4(s.centre, 1.0));
  s.rotation = (a / scale) * s.rotation;
  s.scale *= scale;
  return s;
}
}  // namespace incise::viewer
