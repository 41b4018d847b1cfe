#pragma once
// Derived clip geometry (segment meshes, distance volumes) cached on disk, keyed by a
// hash of everything it was derived from, so reopening a case does not recompute it.
//
// A key is built from named parts: input files by identity (canonical path, size and
// modification time) or by content hash, label sets, and every parameter. The part text
// is stored in the entry and compared on load, so a hash collision is a miss, never a
// wrong answer. Entries are written atomically (temporary file, then rename); an
// unreadable or foreign entry is a miss. Default folder: $XDG_CACHE_HOME/incise, else
// ~/.cache/incise.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/triangle_mesh.h"
#include "segmentation/sdf_volume.h"

namespace incise {

uint64_t fnv1a64(const void* data, size_t bytes, uint64_t seed = 14695981039346656037ull);

class CacheKey {
 public:
  explicit CacheKey(std::string_view kind) { add("kind", kind); }
  CacheKey& add(std::string_view name, std::string_view value);
  CacheKey& add(std::string_view name, double value);
  CacheKey& add(std::string_view name, const std::vector<int32_t>& values);
  // Canonical path, size and modification time; throws std::filesystem::filesystem_error
  // when the file does not exist.
  CacheKey& addFile(std::string_view name, const std::filesystem::path& file);
  CacheKey& addBytes(std::string_view name, const void* data, size_t bytes);  // content hash
  const std::string& text() const { return text_; }
  std::string hex() const;  // 16 hex digits

 private:
  std::string text_;
};

class GeometryCache {
 public:
  explicit GeometryCache(std::filesystem::path directory = defaultDirectory());
  static std::filesystem::path defaultDirectory();
  const std::filesystem::path& directory() const { return dir_; }

  std::optional<TriangleMesh> loadMesh(const CacheKey& key) const;
  void storeMesh(const CacheKey& key, const TriangleMesh& mesh) const;
  std::optional<SignedDistanceVolume> loadSdf(const CacheKey& key) const;
  void storeSdf(const CacheKey& key, const SignedDistanceVolume& sdf) const;
  std::filesystem::path entryPath(const CacheKey& key) const;

 private:
  std::filesystem::path dir_;
};

}  // namespace incise
