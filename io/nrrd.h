#pragma once
// NRRD (.nrrd attached, .nhdr detached; raw, gzip and ascii encodings) and 3D Slicer's
// .seg.nrrd segmentations (labels and names from the Segment<N>_* key/value pairs).
// Written here without a third-party library: a text header and a data block.
#include <filesystem>

#include "io/load.h"

namespace incise {

Volume readNrrdVolume(const std::filesystem::path& path, const LoadOptions& options);
LabelMap readNrrdLabels(const std::filesystem::path& path, const LoadOptions& options);
// .seg.nrrd, or a header carrying Segment<N>_ keys.
bool nrrdLooksLikeLabels(const std::filesystem::path& path);

}  // namespace incise
