#include "app/viewer/slice_view.h"

#include <algorithm>
#include <cmath>

#include "app/viewer/document.h"

namespace incise::viewer {

const char* sliceAxisName(SliceAxis a) {
  switch (a) {
    case SliceAxis::Axial:
      return "axial";
    case SliceAxis::Coronal:
      return "coronal";
    case SliceAxis::Sagittal:
      return "sagittal";
  }
  return "?";
}

namespace {
// Image size (columns, rows) of a slice along `axis`.
glm::ivec2 sliceSize(const Grid& g, SliceAxis axis) {
  switch (axis) {
    case SliceAxis::Axial:
      return {g.dims.x, g.dims.y};
    case SliceAxis::Coronal:
      return {g.dims.x, g.dims.z};
    case SliceAxis::Sagittal:
      return {g.dims.y, g.dims.z};
  }
  return {1, 1};
}
}  // namespace

int sliceCount(const VolumeData& data, SliceAxis axis) {
  const Grid& g = data.grid;
  return axis == SliceAxis::Axial ? g.dims.z : axis == SliceAxis::Coronal ? g.dims.y : g.dims.x;
}

glm::dvec3 sliceToIndex(const VolumeData& data, SliceAxis axis, int index, double col, double row) {
  const Grid& g = data.grid;
  // Index axes whose direction points against the patient axis they mostly follow
  // (RAS-stored NIfTI: i toward the right, j toward anterior) are read backwards, so the
  // image shows the patient's left on the right and anterior / superior up.
  const bool flipI = g.direction[0].x < 0.0, flipJ = g.direction[1].y < 0.0, flipK = g.direction[2].z < 0.0;
  auto along = [](double v, int n, bool flip) { return flip ? double(n - 1) - v : v; };
  const double up = double(g.dims.z - 1) - row;  // superior at the top
  switch (axis) {
    case SliceAxis::Axial:
      return {along(col, g.dims.x, flipI), along(row, g.dims.y, flipJ), double(index)};
    case SliceAxis::Coronal:
      return {along(col, g.dims.x, flipI), double(index), along(up, g.dims.z, flipK)};
    case SliceAxis::Sagittal:
      return {double(index), along(col, g.dims.y, flipJ), along(up, g.dims.z, flipK)};
  }
  return {0, 0, 0};
}

bool insideClipObject(const ClipObject& o, const VolumeData& data, const glm::dvec3& p) {
  if (o.shape) return posedShape(o).sdf(p) < 0.0;
  if (!o.labels.empty() && data.labels) {
    const glm::dvec3 local(glm::inverse(o.transform) * glm::dvec4(p, 1.0));
    const glm::dvec3 idx = data.grid.toIndex(local);
    const glm::ivec3 n(glm::round(idx));
    if (glm::any(glm::lessThan(n, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(n, data.grid.dims))) return false;
    const int l = data.labels->labels[data.grid.linearIndex(n.x, n.y, n.z)];
    return l != 0 && std::find(o.labels.begin(), o.labels.end(), l) != o.labels.end();
  }
  return false;
}

SliceImage renderSlice(const Scene& scene, const VolumeData& data, SliceAxis axis, int index,
                       const SliceOptions& options) {
  const Grid& g = data.grid;
  index = std::clamp(index, 0, sliceCount(data, axis) - 1);
  const glm::ivec2 size = sliceSize(g, axis);
  SliceImage img;
  img.width = size.x;
  img.height = size.y;
  img.pixelWidthMm = axis == SliceAxis::Sagittal ? g.spacing.y : g.spacing.x;
  img.pixelHeightMm = axis == SliceAxis::Axial ? g.spacing.y : g.spacing.z;
  img.rgba.assign(size_t(size.x) * size.y * 4, 255);
  const double lo = scene.tf.level - 0.5 * scene.tf.window, w = std::max(1e-12, scene.tf.window);
  const auto& objects = scene.clip.objects;
  std::vector<uint8_t> inside(size_t(size.x) * size.y * std::max<size_t>(1, objects.size()), 0);
  for (int row = 0; row < size.y; ++row)
    for (int col = 0; col < size.x; ++col) {
      const glm::dvec3 idx = sliceToIndex(data, axis, index, col, row);
      const glm::ivec3 n(idx);
      const size_t li = g.linearIndex(n.x, n.y, n.z);
      const double v = std::clamp((double(data.values[li]) - lo) / w, 0.0, 1.0);
      glm::dvec3 c(v);
      if (data.labels) {
        const int l = data.labels->labels[li];
        if (l != 0) {
          auto it = data.labels->table.find(l);
          const glm::dvec3 lc = it != data.labels->table.end()
                                    ? glm::dvec3(it->second.rgb[0], it->second.rgb[1], it->second.rgb[2]) / 255.0
                                    : glm::dvec3(0.8);
          const double a =
              l == options.highlightLabel ? std::min(1.0, options.labelOpacity * 2.0) : options.labelOpacity;
          c = (1.0 - a) * c + a * lc;
        }
      }
      uint8_t* px = &img.rgba[(size_t(row) * size.x + col) * 4];
      for (int k = 0; k < 3; ++k) px[k] = uint8_t(std::lround(std::clamp(c[k], 0.0, 1.0) * 255.0));
      const glm::dvec3 world = g.toWorld(idx);
      for (size_t o = 0; o < objects.size(); ++o)
        inside[(o * size.y + row) * size.x + col] = insideClipObject(objects[o], data, world) ? 1 : 0;
    }
  // Outlines: pixels inside whose right or lower neighbour is outside (or the reverse).
  for (size_t o = 0; o < objects.size(); ++o) {
    const bool active = int(o) == options.activeObject;
    const uint8_t colour[3] = {uint8_t(active ? 255 : 60), uint8_t(active ? 220 : 220), uint8_t(active ? 40 : 255)};
    const uint8_t* in = &inside[o * size.y * size.x];
    for (int row = 0; row < size.y; ++row)
      for (int col = 0; col < size.x; ++col) {
        const uint8_t a = in[size_t(row) * size.x + col];
        const bool edge = (col + 1 < size.x && in[size_t(row) * size.x + col + 1] != a) ||
                          (row + 1 < size.y && in[size_t(row + 1) * size.x + col] != a);
        if (!edge) continue;
        uint8_t* px = &img.rgba[(size_t(row) * size.x + col) * 4];
        for (int k = 0; k < 3; ++k) px[k] = colour[k];
      }
  }
  return img;
}

}  // namespace incise::viewer
