#include "io/load_support.h"

#include <algorithm>
#include <cctype>
#include <sstream>

#include "io/error.h"

namespace incise {

void checkImageSize(const std::string& file, const std::string& field, uint64_t bytes) {
  if (bytes > kMaxImageBytes)
    throw InputError(file, field,
                     "the header asks for " + std::to_string(bytes / (1024 * 1024)) + " MiB of voxels, more than the " +
                         std::to_string(kMaxImageBytes / (1024 * 1024)) + " MiB limit; the header is probably corrupt");
}

void addNote(const LoadOptions& options, const std::string& file, const std::string& text) {
  if (!options.notes) return;
  const std::string note = file + ": " + text;
  // The same fact seen twice (a folder listed, then loaded) is said once.
  if (std::find(options.notes->begin(), options.notes->end(), note) == options.notes->end())
    options.notes->push_back(note);
}

std::string lowerName(const std::filesystem::path& path) {
  std::string s = path.filename().string();
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void finishLabelMap(LabelMap& lm, const std::string& file, const LoadOptions& options) {
  const auto counts = lm.voxelCounts();
  if (counts.empty()) throw InputError(file, "labels", "the label map is empty: every voxel is 0");
  if (!lm.table.empty()) {
    std::ostringstream missing;
    size_t n = 0;
    for (const auto& [value, count] : counts)
      if (!lm.table.count(value)) missing << (n++ ? ", " : "") << value;
    if (n) addNote(options, file, std::to_string(n) + " label value(s) not in the label table: " + missing.str());
  }
}

}  // namespace incise
