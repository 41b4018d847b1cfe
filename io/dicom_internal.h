#pragma once
// Inside the DICOM reader (not for the app): the header facts of one file, a decoded image,
// their byte form for the trip from the decoder process (io/isolated.h) to the reader, and
// the GDCM-free steps that group files into series and stack slices into a volume.
//
//   dicom_gdcm.cpp      the only file that sees GDCM: scanFile, decodeFile (run in the child)
//   dicom_assembly.cpp  grouping, sorting, spacing, tilt, resampling (pure, fuzzed)
//   dicom_series.cpp    the public entry points: isolation, choosing a series, notes
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "io/load.h"
#include "io/volume.h"

namespace incise::dicom {

enum Tag {
  kSeriesUid,
  kFrameOfReference,
  kOrientation,
  kPosition,
  kRows,
  kColumns,
  kDescription,
  kPixelSpacing,
  kImageType,
  kModality,
  kFrames,
  kManufacturer,
  kTagCount
};

// What the scanner found in one file: the tags above as trimmed text ("" when absent).
struct FileHeader {
  std::string file;
  bool dicom = false;  // GDCM could read the header
  std::array<std::string, kTagCount> tags;
};

// One decoded frame (or a whole multi-slice image) as stored values.
struct Decoded {
  VoxelBuffer voxels;
  double slope = 1.0, intercept = 0.0;
  unsigned dims[3] = {0, 0, 0};
  glm::dvec3 origin{0.0}, row{1, 0, 0}, column{0, 1, 0}, spacing{1.0};
};

std::string serialize(const FileHeader& h);
FileHeader deserializeHeader(const std::string& bytes);
std::string serialize(const Decoded& d);
Decoded deserializeDecoded(const std::string& bytes, const std::string& file);

// The per-frame facts of a multi-frame file (enhanced CT/MR/PET, DICOM SEG): the shared
// functional groups overlaid by each frame's own (PS3.3 C.7.6.16).
struct FrameGeometry {
  glm::dvec3 position{0.0}, row{1, 0, 0}, column{0, 1, 0};
  glm::dvec2 pixelSpacing{0.0};  // (x, y) = (between columns, between rows); 0 when absent
  double slope = 1.0, intercept = 0.0;
  int segment = 0;  // SEG: ReferencedSegmentNumber (0 when absent)
  bool hasPosition = false, hasOrientation = false;
};

struct SegmentEntry {  // one item of a SEG's SegmentSequence
  int number = 0;
  std::string label;
  std::array<uint8_t, 3> rgb{200, 200, 200};  // from RecommendedDisplayCIELabValue when present
};

struct MultiFrame {
  std::string modality, segmentationType;  // SegmentationType: BINARY or FRACTIONAL
  double maxFractional = 0.0;              // MaximumFractionalValue
  double spacingBetweenSlices = 0.0;       // shared PixelMeasures, 0 when absent
  bool perFrameGroups = false;             // PerFrameFunctionalGroupsSequence present
  std::vector<FrameGeometry> frames;
  std::vector<SegmentEntry> segments;
  size_t referencedImages = 0;  // distinct source images the frames were derived from
  std::string referencedSeries;
  Decoded pixels;  // all frames, dims[2] = frames (a binary SEG unpacked to 0/1 bytes)
};

std::string serialize(const MultiFrame& m);
MultiFrame deserializeMultiFrame(const std::string& bytes, const std::string& file);

// GDCM, run inside the decoder process (they may abort on a corrupt file).
FileHeader scanFile(const std::string& file);
Decoded decodeFile(const std::string& file, bool splitMosaic);
MultiFrame decodeMultiFrame(const std::string& file);

struct Slice {
  std::string file;
  glm::dvec3 position{0.0}, row{1, 0, 0}, column{0, 1, 0};
  glm::dvec2 pixelSpacing{1.0};  // (between columns, between rows) = (x, y)
  int rows = 0, columns = 0, frames = 1;
  int frame = -1;  // a frame of a multi-frame file (0-based), -1 for a single-frame file
  bool mosaic = false;
  double along = 0.0;  // position along the slice normal
};

struct Series {
  SeriesSummary summary;
  std::vector<Slice> slices;
};

// Groups image files into series (see dicom_series.h); files without an image are skipped.
std::vector<Series> groupSeries(const std::vector<FileHeader>& headers);
std::string describeSeries(const std::vector<Series>& series);
const Series& chooseSeries(const std::vector<Series>& series, const std::string& folder, const LoadOptions& options);

// Decodes the given slices (in that order); a failure is an InputError naming the file.
using DecodeSlices = std::function<std::vector<Decoded>(const std::vector<Slice>&)>;

// The volume of a series of single-frame slices: sorted along the normal, spacing from the
// positions, uneven spacing and tilt refused or (allowResample) resampled and noted.
Volume stackSeries(const Series& series, const std::string& where, const LoadOptions& options,
                   const DecodeSlices& decode);
// A multi-slice image in one file (Siemens mosaic: `slice` is its header).
Volume mosaicVolume(const Slice& slice, Decoded d, const std::string& modality);
// An enhanced multi-frame image: its frames stacked as the slices of a series (sorted along
// the normal, spacing from the positions, tilt and gaps as for single-frame series).
Volume multiFrameVolume(MultiFrame m, const std::string& file, const std::string& description,
                        const LoadOptions& options);
// A DICOM SEG object as a label map: each frame placed on a regular grid by its position,
// label value = segment number, names and colours from the SegmentSequence, overlaps noted.
LabelMap segmentationLabels(const MultiFrame& m, const std::string& file, const LoadOptions& options);

}  // namespace incise::dicom
