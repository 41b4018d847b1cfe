#pragma once
// Small shared pieces of the readers: the allocation cap, notes to the caller, names.
#include <cstdint>
#include <filesystem>
#include <string>

#include "io/load.h"

namespace incise {

// No reader allocates more than this for one image: a corrupt header asking for
// terabytes is refused with an InputError before any memory is touched.
inline constexpr uint64_t kMaxImageBytes = uint64_t(4) << 30;

// Throws InputError(file, field, ...) when `bytes` exceeds kMaxImageBytes.
void checkImageSize(const std::string& file, const std::string& field, uint64_t bytes);

// Appends a note (resampling done, data narrowed, labels without names) for the caller.
void addNote(const LoadOptions& options, const std::string& file, const std::string& text);

// Common checks once a label map is read: refuses an all-zero map, notes label values
// that the table does not name.
void finishLabelMap(LabelMap& labels, const std::string& file, const LoadOptions& options);

// Lower-case file name, for extension tests (".nii.gz", ".seg.nrrd", ...).
std::string lowerName(const std::filesystem::path& path);
bool endsWith(const std::string& s, const std::string& suffix);

}  // namespace incise
