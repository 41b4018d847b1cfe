// Multi-frame DICOM without GDCM types (see dicom_internal.h): the byte form of a decoded
// multi-frame file, enhanced images stacked as a series, DICOM SEG objects as label maps.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "io/dicom_bytes.h"
#include "io/dicom_internal.h"
#include "io/error.h"
#include "io/load_support.h"
#include "io/segments.h"

namespace incise::dicom {
namespace {

std::string frameName(size_t i) { return "frame " + std::to_string(i + 1); }

std::string mm(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Every frame has a position and an orientation, all orientations agree: the frames' normal.
glm::dvec3 checkFrames(const MultiFrame& m, const std::string& file) {
  if (m.frames.empty()) throw InputError(file, "NumberOfFrames", "no frames");  // found by the dicom_frames fuzzer
  if (!m.perFrameGroups)
    throw InputError(file, "PerFrameFunctionalGroupsSequence",
                     "missing: a multi-frame image needs per-frame positions (PlanePositionSequence)");
  for (size_t i = 0; i < m.frames.size(); ++i) {
    const FrameGeometry& f = m.frames[i];
    if (!f.hasPosition) throw InputError(file, "PlanePositionSequence", frameName(i) + " has no ImagePositionPatient");
    if (!f.hasOrientation)
      throw InputError(file, "PlaneOrientationSequence", frameName(i) + " has no ImageOrientationPatient");
    if (!(f.pixelSpacing.x > 0) || !(f.pixelSpacing.y > 0) || !std::isfinite(f.pixelSpacing.x) ||
        !std::isfinite(f.pixelSpacing.y))
      throw InputError(file, "PixelMeasuresSequence", frameName(i) + " has no positive PixelSpacing");
    // Beyond 1e6 mm (a kilometre) a position is corrupt, and the arithmetic below stays exact.
    const glm::dvec3 values[3] = {f.position, f.row, f.column};
    for (const auto& v : values)
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(v[c]) || std::abs(v[c]) > 1e6)
          throw InputError(file, "PlanePositionSequence",
                           frameName(i) + " has a position or orientation that is not a finite number below 1e6");
    if (!std::isfinite(f.slope) || !std::isfinite(f.intercept))
      throw InputError(file, "PixelValueTransformationSequence", frameName(i) + " has a non-finite rescale");
    const FrameGeometry& a = m.frames[0];
    if (glm::length(f.row - a.row) > 1e-4 || glm::length(f.column - a.column) > 1e-4)
      throw InputError(file, "PlaneOrientationSequence",
                       frameName(i) + " is oriented differently from frame 1 (several stacks in one file)");
  }
  const glm::dvec3 n = glm::cross(m.frames[0].row, m.frames[0].column);
  if (!(glm::length(n) > 1e-6))
    throw InputError(file, "PlaneOrientationSequence", "row and column directions are parallel or zero");
  return glm::normalize(n);
}

Decoded frameOf(const MultiFrame& m, size_t i) {
  Decoded d;
  const size_t plane = size_t(m.pixels.dims[0]) * m.pixels.dims[1];
  d.dims[0] = m.pixels.dims[0];
  d.dims[1] = m.pixels.dims[1];
  d.dims[2] = 1;
  d.voxels = std::visit(
      [&](const auto& v) -> VoxelBuffer {
        using V = std::decay_t<decltype(v)>;
        return V(v.begin() + std::ptrdiff_t(i * plane), v.begin() + std::ptrdiff_t((i + 1) * plane));
      },
      m.pixels.voxels);
  d.slope = m.frames[i].slope;
  d.intercept = m.frames[i].intercept;
  return d;
}

}  // namespace

std::string serialize(const MultiFrame& m) {
  Writer w;
  w.put(m.modality);
  w.put(m.segmentationType);
  w.put(m.maxFractional);
  w.put(m.spacingBetweenSlices);
  w.put(uint8_t(m.perFrameGroups));
  w.put(uint64_t(m.frames.size()));
  for (const auto& f : m.frames) {
    w.put(f.position);
    w.put(f.row);
    w.put(f.column);
    w.put(f.pixelSpacing.x);
    w.put(f.pixelSpacing.y);
    w.put(f.slope);
    w.put(f.intercept);
    w.put(int32_t(f.segment));
    w.put(uint8_t(f.hasPosition));
    w.put(uint8_t(f.hasOrientation));
  }
  w.put(uint64_t(m.segments.size()));
  for (const auto& s : m.segments) {
    w.put(int32_t(s.number));
    w.put(s.label);
    w.put(s.rgb);
  }
  w.put(uint64_t(m.referencedImages));
  w.put(m.referencedSeries);
  w.put(serialize(m.pixels));
  return w.bytes;
}

MultiFrame deserializeMultiFrame(const std::string& bytes, const std::string& file) {
  Reader r(bytes, file);
  MultiFrame m;
  m.modality = r.string();
  m.segmentationType = r.string();
  m.maxFractional = r.get<double>();
  m.spacingBetweenSlices = r.get<double>();
  m.perFrameGroups = r.get<uint8_t>() != 0;
  const uint64_t frames = r.get<uint64_t>();
  r.need(frames * 100);  // each frame is 100 bytes: never reserve more than was sent
  m.frames.resize(size_t(frames));
  for (auto& f : m.frames) {
    f.position = r.vec3();
    f.row = r.vec3();
    f.column = r.vec3();
    f.pixelSpacing.x = r.get<double>();
    f.pixelSpacing.y = r.get<double>();
    f.slope = r.get<double>();
    f.intercept = r.get<double>();
    f.segment = r.get<int32_t>();
    f.hasPosition = r.get<uint8_t>() != 0;
    f.hasOrientation = r.get<uint8_t>() != 0;
  }
  const uint64_t segments = r.get<uint64_t>();
  r.need(segments * 15);
  m.segments.resize(size_t(segments));
  for (auto& s : m.segments) {
    s.number = r.get<int32_t>();
    s.label = r.string();
    s.rgb = r.get<std::array<uint8_t, 3>>();
  }
  m.referencedImages = size_t(r.get<uint64_t>());
  m.referencedSeries = r.string();
  m.pixels = deserializeDecoded(r.string(), file);
  if (m.frames.size() != m.pixels.dims[2])
    throw InputError(file, "DICOM", "the decoder process sent a result of the wrong size");
  return m;
}

Volume multiFrameVolume(MultiFrame m, const std::string& file, const std::string& description,
                        const LoadOptions& options) {
  const glm::dvec3 normal = checkFrames(m, file);
  Series series;
  series.summary.modality = m.modality;
  series.summary.description = description;
  for (size_t i = 0; i < m.frames.size(); ++i) {
    const FrameGeometry& f = m.frames[i];
    Slice s;
    s.file = file + " " + frameName(i);
    s.frame = int(i);
    s.position = f.position;
    s.row = glm::normalize(f.row);
    s.column = glm::normalize(f.column);
    s.pixelSpacing = f.pixelSpacing;
    s.columns = int(m.pixels.dims[0]);
    s.rows = int(m.pixels.dims[1]);
    s.along = glm::dot(f.position, normal);
    series.slices.push_back(s);
  }
  addNote(options, file,
          "multi-frame image: " + std::to_string(m.frames.size()) + " frames placed by their PlanePositionSequence");
  return stackSeries(series, file, options, [&](const std::vector<Slice>& slices) {
    std::vector<Decoded> out;
    for (const auto& s : slices) out.push_back(frameOf(m, size_t(s.frame)));
    return out;
  });
}

LabelMap segmentationLabels(const MultiFrame& m, const std::string& file, const LoadOptions& options) {
  if (m.segmentationType != "BINARY" && m.segmentationType != "FRACTIONAL")
    throw InputError(file, "SegmentationType", "expected BINARY or FRACTIONAL, got '" + m.segmentationType + "'");
  if (m.segmentationType == "FRACTIONAL" && !(m.maxFractional > 0))
    throw InputError(file, "MaximumFractionalValue", "a FRACTIONAL segmentation needs a value above 0");
  if (m.segments.empty()) throw InputError(file, "SegmentSequence", "missing or empty: no segments described");
  const glm::dvec3 normal = checkFrames(m, file);
  std::map<int, size_t> segmentIndex;
  for (size_t s = 0; s < m.segments.size(); ++s) {
    const int n = m.segments[s].number;
    if (n <= 0 || !segmentIndex.emplace(n, s).second)
      throw InputError(file, "SegmentSequence",
                       "segment number " + std::to_string(n) + " is not positive or used twice");
  }

  // The grid: the frames' plane, slices from the lowest position along the normal, one slice
  // step apart (SpacingBetweenSlices, else the smallest distance between frame positions).
  const FrameGeometry& f0 = m.frames[0];
  std::vector<double> along;
  for (const auto& f : m.frames) along.push_back(glm::dot(f.position, normal));
  std::vector<double> levels = along;
  std::sort(levels.begin(), levels.end());
  double step = m.spacingBetweenSlices;
  if (!(step > 0)) {
    step = 0;
    for (size_t k = 1; k < levels.size(); ++k)
      if (levels[k] - levels[k - 1] > 1e-3 && (step == 0 || levels[k] - levels[k - 1] < step))
        step = levels[k] - levels[k - 1];
    if (step == 0) step = 1.0;  // one plane: any thickness
  }
  if (!std::isfinite(step) || step < 1e-3)
    throw InputError(file, "SpacingBetweenSlices", "expected a slice spacing of at least 0.001 mm, got " + mm(step));
  const size_t lowest = size_t(std::min_element(along.begin(), along.end()) - along.begin());
  const glm::dvec3 origin = m.frames[lowest].position;
  const double tol = std::max(0.01, 0.01 * step);
  std::vector<int> sliceOf(m.frames.size());
  int slices = 0;
  for (size_t i = 0; i < m.frames.size(); ++i) {
    const glm::dvec3 d = m.frames[i].position - origin;
    const double k = glm::dot(d, normal) / step;
    if (glm::length(d - glm::dot(d, normal) * normal) > tol)
      throw InputError(file, "PlanePositionSequence",
                       frameName(i) + " is shifted in-plane against frame " + std::to_string(lowest + 1) +
                           " (tilted or scattered frames are not on one grid)");
    if (std::abs(k - std::round(k)) * step > tol)
      throw InputError(file, "PlanePositionSequence",
                       frameName(i) + " lies between the slices of the " + mm(step) + " mm grid");
    checkImageSize(file, "PlanePositionSequence",
                   uint64_t(m.pixels.dims[0]) * m.pixels.dims[1] * 4 * uint64_t(std::min(k + 1.0, 1e12)));
    sliceOf[i] = int(std::lround(k));
    slices = std::max(slices, sliceOf[i] + 1);
    checkImageSize(file, "PlanePositionSequence", uint64_t(m.pixels.dims[0]) * m.pixels.dims[1] * uint64_t(slices) * 4);
  }
  LabelMap lm;
  Grid& g = lm.grid;
  g.dims = {int(m.pixels.dims[0]), int(m.pixels.dims[1]), slices};
  g.spacing = {f0.pixelSpacing.x, f0.pixelSpacing.y, step};
  g.origin = origin;
  g.direction = glm::dmat3(glm::normalize(f0.row), glm::normalize(f0.column), normal);
  g.validate(file);

  // Which frame holds segment s on slice k.
  std::vector<std::vector<int>> frameAt(m.segments.size(), std::vector<int>(size_t(slices), -1));
  for (size_t i = 0; i < m.frames.size(); ++i) {
    const auto it = segmentIndex.find(m.frames[i].segment);
    if (it == segmentIndex.end())
      throw InputError(file, "SegmentIdentificationSequence",
                       frameName(i) + " refers to segment " + std::to_string(m.frames[i].segment) +
                           ", which the SegmentSequence does not describe");
    int& slot = frameAt[it->second][size_t(sliceOf[i])];
    if (slot >= 0)
      throw InputError(file, "PlanePositionSequence",
                       frameName(size_t(slot)) + " and " + frameName(i) + " both hold segment " +
                           std::to_string(it->first) + " at one position");
    slot = int(i);
  }
  const bool fractional = m.segmentationType == "FRACTIONAL";
  const double threshold = fractional ? m.maxFractional / 2.0 : 0.5;
  if (fractional)
    addNote(options, file,
            "fractional segmentation: voxels at or above half the MaximumFractionalValue (" +
                std::to_string(int(m.maxFractional)) + ") are inside");
  std::vector<SegmentLabel> labels;
  for (const auto& s : m.segments) labels.push_back({s.number, {s.label, s.rgb}});
  const size_t plane = size_t(g.dims.x) * size_t(g.dims.y);
  std::visit(
      [&](const auto& px) {
        flattenSegments(
            lm, labels,
            [&](size_t s, size_t v) {
              const int frame = frameAt[s][v / plane];
              return frame >= 0 && double(px[size_t(frame) * plane + v % plane]) >= threshold;
            },
            file, options);
      },
      m.pixels.voxels);
  std::ostringstream note;
  note << "DICOM SEG (" << m.segmentationType << "): " << m.segments.size() << " segment(s) on " << m.frames.size()
       << " frame(s), " << slices << " slice(s) " << step << " mm apart";
  if (m.referencedImages > 0) note << ", derived from " << m.referencedImages << " source image(s)";
  if (!m.referencedSeries.empty()) note << " of series " << m.referencedSeries;
  addNote(options, file, note.str());
  finishLabelMap(lm, file, options);
  return lm;
}

}  // namespace incise::dicom
