#pragma once
// The viewer's document: the scene being edited, the edits the window offers (GL-free,
// so tests can drive them without a window), undo / redo of every edit to the cut, and
// the per-case autosave that restores placed cuts when the case is opened again.
//
// What the user edits is `scene()`; what is rendered and saved is `effectiveScene()`:
// the same scene plus the keyhole (a cylinder, or a cone from the eye) while it is on.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/triangle_mesh.h"
#include "render/scene.h"
#include "render/volume_data.h"

namespace incise::viewer {

// Everything that undo / redo restores (the camera and window/level are views, not edits).
struct CutState {
  ClipSettings clip;
  std::vector<SegmentStyle> segments;
  Shading shading;
  bool keyhole = false;
  double keyholeRadiusMm = 15.0;
  bool keyholeCone = false;  // a cone from the eye (else a view-aligned cylinder)
};
// Same content (compared through the scene file's JSON form).
bool sameCut(const CutState& a, const CutState& b);

// Bounded undo / redo stacks of CutState snapshots.
class EditHistory {
 public:
  explicit EditHistory(size_t limit = 200) : limit_(limit) {}
  // `before`: the state before an edit that has now happened.
  void push(const CutState& before);
  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  // Returns the state to restore; `current` goes on the other stack.
  std::optional<CutState> undo(const CutState& current);
  std::optional<CutState> redo(const CutState& current);
  size_t undoDepth() const { return undo_.size(); }

 private:
  size_t limit_;
  std::vector<CutState> undo_, redo_;
};

// Where a case's autosave lives: $XDG_STATE_HOME/incise/autosave (or
// ~/.local/state/incise/autosave) / <name>-<hash of the case key>.scene.json.
std::string caseKey(const VolumeSource& source);
std::filesystem::path autosaveDirectory();
std::filesystem::path autosavePath(const VolumeSource& source, const std::filesystem::path& directory);

class Document {
 public:
  Document() = default;
  explicit Document(Scene scene) : scene_(std::move(scene)) {}

  const Scene& scene() const { return scene_; }
  // Camera, window/level, render size: views, not undone (call touch() after a change).
  Scene& view() { return scene_; }
  // Cut edits (clip, segments, shading, keyhole) between beginEdit and commitEdit.
  Scene& cut() { return scene_; }
  Scene effectiveScene() const;
  // The keyhole's clip object for a view ray from `eye` to world point `hit`, where it ends.
  // The cylinder (analytic or ray-depth clipping) has the keyhole radius along its length;
  // the cone (ray-depth clipping: a mesh, the file setKeyholeConeMesh names) has its apex
  // at the eye and the keyhole radius at `hit`. Either one moves by its pose alone.
  void setKeyholeRay(const glm::dvec3& eye, const glm::dvec3& hit);
  void setKeyholeConeMesh(const std::filesystem::path& path) { coneMesh_ = path; }
  bool keyholeActive() const { return keyhole_ && keyholeHit_.has_value(); }
  std::string keyholeProblem() const;  // why the keyhole is not drawn ("" when it is)

  CutState cutState() const;
  bool& keyhole() { return keyhole_; }
  bool& keyholeCone() { return keyholeCone_; }
  double& keyholeRadiusMm() { return keyholeRadius_; }
  // One undoable edit: beginEdit() before changing cut(), commitEdit() after; a drag
  // begins at press and commits at release (intermediate poses bump the revision).
  void beginEdit();
  void commitEdit();  // records the edit if anything changed
  bool editOpen() const { return before_.has_value(); }
  template <class F>
  void edit(F&& f) {
    beginEdit();
    f();
    commitEdit();
  }
  bool undo();
  bool redo();
  const EditHistory& history() const { return history_; }
  // Increments on every change of the scene (edits, view changes through touch()).
  uint64_t revision() const { return revision_; }
  void touch() { ++revision_; }

  // Segment edits (labels of the scene's label map).
  SegmentVisibility visibilityOf(int label) const;
  void cycleVisibility(int label);  // shown -> ghosted -> cut away -> shown
  void setVisibility(int label, SegmentVisibility v);
  // The segments become one clip object (replacing the clip objects), technique `t`.
  void clipWithSegments(const std::vector<int>& labels, ClipMode mode, ClipTechnique t);
  // A procedural shape at `centre` sized to `sizeMm` becomes the clip object.
  void clipWithShape(ShapeKind kind, const glm::dvec3& centre, double sizeMm, const glm::dmat3& rotation,
                     ClipTechnique t);
  void clipWithMesh(const std::string& path, ClipTechnique t);

  // World centre of clip object `i` (shape centre or segment centroid, posed).
  glm::dvec3 objectCentre(size_t i, const VolumeData& data) const;
  // Pose edits of clip object `i` (call between beginEdit and commitEdit).
  void translateObject(size_t i, const glm::dvec3& delta);
  void rotateObject(size_t i, const glm::dmat3& rotation, const glm::dvec3& centre);
  void scaleObject(size_t i, double factor, const glm::dvec3& centre);

  // The clip techniques that can draw the current clip objects, in the order T cycles.
  std::vector<ClipTechnique> techniquesFor() const;

 private:
  void setCutState(const CutState& s);
  Scene scene_;
  bool keyhole_ = false, keyholeCone_ = false;
  double keyholeRadius_ = 15.0;
  std::filesystem::path coneMesh_;
  std::optional<glm::dvec3> keyholeEye_, keyholeHit_;
  std::optional<CutState> before_;
  EditHistory history_;
  uint64_t revision_ = 0;
  mutable std::map<std::vector<int>, glm::dvec3> centroidCache_;
};

// The keyhole cone in its own frame: apex at the origin, axis +z, radius 1 at z = 1, closed
// by its base, outward-oriented (counter-clockwise seen from outside), `segments` around.
TriangleMesh keyholeConeMesh(int segments = 64);
// Writes it (OBJ, atomically) to <directory>/keyhole-cone.obj unless that file is there;
// returns the path. Throws on a file that cannot be written.
std::filesystem::path writeKeyholeConeMesh(const std::filesystem::path& directory);
// The cone's pose for a keyhole from `eye` to `hit` with `radiusMm` at `hit`.
glm::dmat4 keyholeConePose(const glm::dvec3& eye, const glm::dvec3& hit, double radiusMm);

// Centroid (world mm) of the voxels with one of `labels`; the grid centre when none.
glm::dvec3 segmentCentroid(const VolumeData& data, const std::vector<int>& labels);

}  // namespace incise::viewer

namespace incise::viewer {
// The shape of a procedural clip object with its transform (rotation, uniform scale,
// translation) folded in; the transform's similarity part only.
ClipShape posedShape(const ClipObject& o);
}  // namespace incise::viewer
