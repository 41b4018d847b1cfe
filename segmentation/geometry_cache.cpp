#include "segmentation/geometry_cache.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <sstream>
#include <unistd.h>

namespace incise {
namespace {

constexpr char kMagic[8] = {'I', 'N', 'C', 'G', 'C', 'A', 'C', '1'};
enum : uint32_t { kMesh = 1, kSdf = 2 };

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
bool get(std::istream& i, T& v) {
  return bool(i.read(reinterpret_cast<char*>(&v), sizeof(T)));
}
template <class T>
void putVec(std::ostream& o, const std::vector<T>& v) {
  put(o, uint64_t(v.size()));
  o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}
template <class T>
bool getVec(std::istream& i, std::vector<T>& v, uint64_t maxCount) {
  uint64_t n = 0;
  if (!get(i, n) || n > maxCount) return false;
  v.resize(size_t(n));
  return bool(i.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T))));
}

// Opens an entry and checks magic, kind and key text; the stream is left at the payload.
bool openEntry(std::ifstream& in, const std::filesystem::path& p, uint32_t kind, const std::string& key) {
  in.open(p, std::ios::binary);
  if (!in) return false;
  char magic[8];
  uint32_t k = 0;
  std::vector<char> text;
  if (!in.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0 || !get(in, k) || k != kind) return false;
  if (!getVec(in, text, 1u << 20)) return false;
  return std::string(text.begin(), text.end()) == key;
}

void writeAtomically(const std::filesystem::path& p, uint32_t kind, const std::string& key,
                     const std::function<void(std::ostream&)>& payload) {
  std::filesystem::create_directories(p.parent_path());
  const std::filesystem::path tmp = p.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) throw std::runtime_error("cannot write cache entry " + tmp.string());
    o.write(kMagic, 8);
    put(o, kind);
    putVec(o, std::vector<char>(key.begin(), key.end()));
    payload(o);
    if (!o.flush()) throw std::runtime_error("cannot write cache entry " + tmp.string());
  }
  std::filesystem::rename(tmp, p);
}

}  // namespace

uint64_t fnv1a64(const void* data, size_t bytes, uint64_t seed) {
  const auto* p = static_cast<const uint8_t*>(data);
  uint64_t h = seed;
  for (size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

CacheKey& CacheKey::add(std::string_view name, std::string_view value) {
  text_ += std::string(name) + "=" + std::string(value) + "\n";
  return *this;
}

CacheKey& CacheKey::add(std::string_view name, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return add(name, std::string_view(buf));
}

CacheKey& CacheKey::add(std::string_view name, const std::vector<int32_t>& values) {
  std::string s;
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) s += ',';
    s += std::to_string(values[i]);
  }
  return add(name, s);
}

CacheKey& CacheKey::addFile(std::string_view name, const std::filesystem::path& file) {
  const auto canonical = std::filesystem::canonical(file);
  const auto size = std::filesystem::file_size(canonical);
  const auto mtime = std::filesystem::last_write_time(canonical).time_since_epoch();
  std::ostringstream s;
  s << canonical.string() << "|" << size << "|" << std::chrono::duration_cast<std::chrono::nanoseconds>(mtime).count();
  return add(name, s.str());
}

CacheKey& CacheKey::addBytes(std::string_view name, const void* data, size_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx/%zu", static_cast<unsigned long long>(fnv1a64(data, bytes)), bytes);
  return add(name, std::string_view(buf));
}

std::string CacheKey::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a64(text_.data(), text_.size())));
  return buf;
}

GeometryCache::GeometryCache(std::filesystem::path directory) : dir_(std::move(directory)) {}

std::filesystem::path GeometryCache::defaultDirectory() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "incise";
  if (const char* h = std::getenv("HOME"); h && *h) return std::filesystem::path(h) / ".cache" / "incise";
  return std::filesystem::temp_directory_path() / "incise-cache";
}

std::filesystem::path GeometryCache::entryPath(const CacheKey& key) const { return dir_ / (key.hex() + ".bin"); }

std::optional<TriangleMesh> GeometryCache::loadMesh(const CacheKey& key) const {
  std::ifstream in;
  if (!openEntry(in, entryPath(key), kMesh, key.text())) return std::nullopt;
  TriangleMesh m;
  if (!getVec(in, m.vertices, 1ull << 32) || !getVec(in, m.triangles, 1ull << 32)) return std::nullopt;
  for (const auto& t : m.triangles)
    for (uint32_t v : t)
      if (v >= m.vertices.size()) return std::nullopt;
  return m;
}

void GeometryCache::storeMesh(const CacheKey& key, const TriangleMesh& mesh) const {
  writeAtomically(entryPath(key), kMesh, key.text(), [&](std::ostream& o) {
    putVec(o, mesh.vertices);
    putVec(o, mesh.triangles);
  });
}

std::optional<SignedDistanceVolume> GeometryCache::loadSdf(const CacheKey& key) const {
  std::ifstream in;
  if (!openEntry(in, entryPath(key), kSdf, key.text())) return std::nullopt;
  SignedDistanceVolume s;
  if (!get(in, s.grid.dims) || !get(in, s.grid.spacing) || !get(in, s.grid.origin) || !get(in, s.grid.direction) ||
      !get(in, s.band) || !getVec(in, s.distance, 1ull << 34))
    return std::nullopt;
  if (glm::any(glm::lessThanEqual(s.grid.dims, glm::ivec3(0))) || s.distance.size() != s.grid.voxelCount())
    return std::nullopt;
  return s;
}

void GeometryCache::storeSdf(const CacheKey& key, const SignedDistanceVolume& sdf) const {
  writeAtomically(entryPath(key), kSdf, key.text(), [&](std::ostream& o) {
    put(o, sdf.grid.dims);
    put(o, sdf.grid.spacing);
    put(o, sdf.grid.origin);
    put(o, sdf.grid.direction);
    put(o, sdf.band);
    putVec(o, sdf.distance);
  });
}

}  // namespace incise
