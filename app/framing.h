#pragma once
// Camera framing for scenes that leave the camera (or some of its fields) out, and for
// illustrations: what the transfer function shows of the volume fills 90% of the image's
// binding side (`--frame content`, the default), or the grid's box (`--frame volume`), or
// only what stays visible after clipping (`--frame visible`).
// And the check that a camera sees the volume at all.
#include <optional>
#include <string>
#include <vector>

#include "render/scene.h"
#include "render/volume_data.h"

namespace incise {

enum class FrameMode { Volume, Content, Visible };
template <>
struct EnumNames<FrameMode> {
  static constexpr const char* what = "framing";
  static constexpr EnumName<FrameMode> table[] = {
      {FrameMode::Volume, "volume"}, {FrameMode::Content, "content"}, {FrameMode::Visible, "visible"}};
};

inline constexpr double kFrameFill = 0.9;  // of the image's binding side

// The 8 corners (world, mm) of the grid's extent (voxel centres +- half a voxel).
std::vector<glm::dvec3> gridCorners(const Grid& grid);
// Points (world, mm) of what the scene shows, sampled on a lattice of at most ~96 points a
// side: voxels with a non-zero extinction in the transfer function and not hidden by segment
// styles; with `clipped`, also kept by the clip (shapes by their signed distance, segments by
// the label map, mesh files by their exact winding along the lattice's rows). Framing the points themselves, not their
// bounding box, fills the image with a rounded body. Empty when nothing is shown.
std::vector<glm::dvec3> shownPoints(const Scene& scene, const VolumeData& data, bool clipped);
// What `mode` frames: the grid's corners (volume), what the transfer function shows
// (content, the default), or that after clipping (visible). An empty selection falls back
// to the grid (with a note).
std::vector<glm::dvec3> framedPoints(const Scene& scene, const VolumeData& data, FrameMode mode,
                                     std::vector<std::string>* notes = nullptr);
// Frames scene.camera on `corners`, keeping the fields in `keep`.
void frameCamera(Scene& scene, const std::vector<glm::dvec3>& corners, Camera::Keep keep = {});
// False when no pixel's ray meets the volume's extent beyond the near plane (the far plane bounds no
// ray: docs/conventions.md).
bool cameraSeesVolume(const Camera& camera, const Grid& grid, int width, int height);
// The warning for a camera that sees nothing, naming where it looks.
std::string cameraSeesNothingWarning(const Camera& camera, const Grid& grid);

}  // namespace incise
