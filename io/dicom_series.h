#pragma once
// DICOM series through GDCM (the only file that sees GDCM types is dicom_series.cpp).
//
// A folder is scanned (recursively) and its image files are grouped into series: by
// SeriesInstanceUID where present, always split further by orientation and matrix size,
// and by frame of reference + orientation + size where the UID is empty or missing.
// Slices are sorted by ImagePositionPatient along the slice normal (row x column);
// the slice spacing comes from those positions, never from SliceThickness. Uneven
// spacing, missing slices and gantry tilt are refused unless LoadOptions::allowResample
// asks for an explicit, reported resampling onto a regular orthogonal grid.
// A single Siemens MOSAIC file is split into its slices.
#include <filesystem>
#include <vector>

#include "io/load.h"

namespace incise {

// `path`: a folder (choose with LoadOptions::series when it holds several series) or one
// DICOM file (a mosaic, or the series it belongs to in its folder).
Volume readDicomSeries(const std::filesystem::path& path, const LoadOptions& options);
// A DICOM SEG object (a file, or a folder holding one) as a label map.
LabelMap readDicomSegmentation(const std::filesystem::path& path, const LoadOptions& options);
// True for a DICOM file whose Modality is SEG.
bool dicomLooksLikeLabels(const std::filesystem::path& path);
// True for a folder or for a file with the DICOM 'DICM' magic at byte 128.
bool isDicomFile(const std::filesystem::path& path);

}  // namespace incise
