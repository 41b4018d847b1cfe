#pragma once
// Label tables (value -> name, colour) from the places segmentation tools put them:
// the CaretExtension XML of a NIfTI header extension (TotalSegmentator, Connectome
// Workbench), a sidecar TSV (`value name R G B ...`, colours 0..1 or 0..255) and a
// 3D Slicer colour table (`value name r g b a`, 0..255).
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "io/label_map.h"

namespace incise {

using LabelTable = std::map<int32_t, LabelInfo>;

// Parses <Label Key="1" Red="0.0" Green="1.0" Blue="0.0" ...><![CDATA[spleen]]></Label>.
LabelTable parseCaretLabelTable(const std::string& xml);
// Parses a TSV or a Slicer colour table (both: whitespace-separated, '#' comments).
// Throws InputError naming `file` and the line when a row is malformed.
LabelTable parseLabelTableText(const std::string& text, const std::string& file);
LabelTable readLabelTableFile(const std::filesystem::path& path);

// The sidecar table next to an image, if any: <stem>.labels.tsv, <stem>.ctbl,
// <stem>_ColorTable.txt (stem without .nii.gz / .nii / .nrrd / .seg.nrrd / .nhdr).
std::optional<std::filesystem::path> findSidecarLabelTable(const std::filesystem::path& image);
// The image's stem as used above ("example_seg" for example_seg.nii.gz).
std::string imageStem(const std::filesystem::path& image);

// The TSV text saveNifti writes next to a label map.
std::string formatLabelTableTsv(const LabelTable& table, const std::string& comment);

}  // namespace incise
