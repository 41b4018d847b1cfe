#include "io/mesh_files.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "io/error.h"
#include "io/isolated.h"
#include "io/image_write.h"
#include "io/load_support.h"
#include "io/vtk_bridge.h"

namespace incise {
namespace {

std::string readAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "file", std::filesystem::exists(path) ? "cannot open" : "does not exist");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Merges STL's per-triangle corners into shared vertices (exact coordinate match).
struct VertexWelder {
  TriangleMesh& mesh;
  std::map<std::array<double, 3>, uint32_t> index;
  uint32_t add(const glm::dvec3& p) {
    auto [it, added] = index.try_emplace({p.x, p.y, p.z}, uint32_t(mesh.vertices.size()));
    if (added) mesh.vertices.push_back(p);
    return it->second;
  }
};

TriangleMesh readStl(const std::filesystem::path& path) {
  const std::string bytes = readAll(path);
  const std::string file = path.string();
  TriangleMesh mesh;
  VertexWelder weld{mesh, {}};
  // Binary when the size matches the triangle count (ASCII files may also start with "solid").
  if (bytes.size() >= 84) {
    uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + uint64_t(n) * 50) {
      for (uint32_t t = 0; t < n; ++t) {
        const char* rec = bytes.data() + 84 + size_t(t) * 50 + 12;
        std::array<uint32_t, 3> tri;
        for (int c = 0; c < 3; ++c) {
          float v[3];
          std::memcpy(v, rec + 12 * c, 12);
          tri[size_t(c)] = weld.add({v[0], v[1], v[2]});
        }
        mesh.triangles.push_back(tri);
      }
      return mesh;
    }
  }
  if (bytes.rfind("solid", 0) != 0) {
    if (bytes.size() >= 84)
      throw InputError(file, "STL", "binary STL size does not match its triangle count (truncated?)");
    throw InputError(file, "STL", "neither binary STL nor ASCII 'solid'");
  }
  std::istringstream in(bytes);
  std::string word;
  std::vector<uint32_t> corners;
  while (in >> word) {
    if (word != "vertex") continue;
    glm::dvec3 p;
    if (!(in >> p.x >> p.y >> p.z)) throw InputError(file, "vertex", "expected three numbers after 'vertex'");
    corners.push_back(weld.add(p));
    if (corners.size() == 3) {
      mesh.triangles.push_back({corners[0], corners[1], corners[2]});
      corners.clear();
    }
  }
  return mesh;
}

// Resolves an OBJ index (1-based, negative = relative to the end).
long objIndex(long i, size_t count) { return i < 0 ? long(count) + i : i - 1; }

TriangleMesh readObj(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::istringstream in(readAll(path));
  TriangleMesh mesh;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    std::istringstream s(line);
    std::string kind;
    s >> kind;
    if (kind == "v") {
      glm::dvec3 p;
      std::string x, y, z;
      if (!(s >> x >> y >> z)) throw InputError(file, "line " + std::to_string(lineNo), "vertex needs x y z");
      p = {std::strtod(x.c_str(), nullptr), std::strtod(y.c_str(), nullptr), std::strtod(z.c_str(), nullptr)};
      mesh.vertices.push_back(p);
    } else if (kind == "f") {
      std::vector<long> idx;
      for (std::string corner; s >> corner;) {
        const long i = std::strtol(corner.c_str(), nullptr, 10);  // "7/3/2" -> 7
        const long r = objIndex(i, mesh.vertices.size());
        if (i == 0 || r < 0 || size_t(r) >= mesh.vertices.size())
          throw InputError(
              file, "line " + std::to_string(lineNo),
              "face index " + corner + " out of range (" + std::to_string(mesh.vertices.size()) + " vertices so far)");
        idx.push_back(r);
      }
      for (size_t k = 2; k < idx.size(); ++k)  // fan triangulation of polygons
        mesh.triangles.push_back({uint32_t(idx[0]), uint32_t(idx[k - 1]), uint32_t(idx[k])});
    }
  }
  return mesh;
}

TriangleMesh readOff(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::string text = readAll(path);
  // Strip comments.
  std::string clean;
  std::istringstream lines(text);
  for (std::string l; std::getline(lines, l);) clean += l.substr(0, l.find('#')) + "\n";
  std::istringstream in(clean);
  std::string magic;
  in >> magic;
  if (magic != "OFF") throw InputError(file, "magic", "expected 'OFF'");
  long nv = 0, nf = 0, ne = 0;
  if (!(in >> nv >> nf >> ne) || nv < 0 || nf < 0)
    throw InputError(file, "header", "expected vertex, face and edge counts");
  if (uint64_t(nv) * 24 > kMaxImageBytes || uint64_t(nf) * 12 > kMaxImageBytes)
    throw InputError(file, "header", "vertex/face counts are implausibly large");
  TriangleMesh mesh;
  mesh.vertices.resize(size_t(nv));
  for (auto& p : mesh.vertices)
    if (!(in >> p.x >> p.y >> p.z)) throw InputError(file, "vertices", "truncated: fewer vertices than declared");
  for (long f = 0; f < nf; ++f) {
    long k;
    if (!(in >> k) || k < 3) throw InputError(file, "faces", "truncated or malformed face " + std::to_string(f));
    std::vector<long> idx(static_cast<size_t>(k));
    for (auto& i : idx)
      if (!(in >> i)) throw InputError(file, "faces", "truncated face " + std::to_string(f));
    for (long i : idx)
      if (i < 0 || i >= nv)
        throw InputError(file, "faces", "face " + std::to_string(f) + " index " + std::to_string(i) + " out of range");
    for (size_t c = 2; c < idx.size(); ++c)
      mesh.triangles.push_back({uint32_t(idx[0]), uint32_t(idx[c - 1]), uint32_t(idx[c])});
  }
  return mesh;
}

std::vector<uint8_t> stlBytes(const TriangleMesh& mesh) {
  std::vector<uint8_t> b(84 + mesh.triangles.size() * 50, 0);
  const char header[] = "incise binary STL, mm, LPS";
  std::memcpy(b.data(), header, sizeof header);
  const uint32_t n = uint32_t(mesh.triangles.size());
  std::memcpy(b.data() + 80, &n, 4);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const glm::dvec3 nrm =
        glm::cross(mesh.vertices[tri[1]] - mesh.vertices[tri[0]], mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    const double l = glm::length(nrm);
    float v[12];
    for (int c = 0; c < 3; ++c) v[c] = l > 0 ? float(nrm[c] / l) : 0.0f;
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) v[3 + 3 * k + c] = float(mesh.vertices[tri[size_t(k)]][c]);
    std::memcpy(b.data() + 84 + t * 50, v, 48);
  }
  return b;
}

std::string textBytes(const TriangleMesh& mesh, bool obj) {
  std::ostringstream s;
  s.precision(17);
  if (obj)
    s << "# incise mesh, mm, LPS\n";
  else
    s << "OFF\n" << mesh.vertices.size() << " " << mesh.triangles.size() << " 0\n";
  for (const auto& p : mesh.vertices) s << (obj ? "v " : "") << p.x << " " << p.y << " " << p.z << "\n";
  for (const auto& t : mesh.triangles) {
    if (obj)
      s << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
    else
      s << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  }
  return s.str();
}

}  // namespace

bool isMeshPath(const std::filesystem::path& path) {
  const std::string n = lowerName(path);
  for (const char* e : {".stl", ".obj", ".ply", ".off", ".vtk", ".vtp"})
    if (endsWith(n, e)) return true;
  return false;
}

void validateMesh(const TriangleMesh& mesh, const std::string& file) {
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& p = mesh.vertices[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(file, "vertices", "vertex " + std::to_string(i) + " is NaN or Inf");
  }
  if (mesh.triangles.empty()) throw InputError(file, "faces", "the mesh has no triangles");
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t v : mesh.triangles[t])
      if (v >= mesh.vertices.size())
        throw InputError(file, "faces",
                         "triangle " + std::to_string(t) + " uses vertex " + std::to_string(v) + " of " +
                             std::to_string(mesh.vertices.size()));
}

namespace {

std::string serializeMesh(const TriangleMesh& m) {
  const uint64_t nv = m.vertices.size(), nt = m.triangles.size();
  std::string out(16 + nv * sizeof(glm::dvec3) + nt * sizeof(m.triangles[0]), '\0');
  std::memcpy(out.data(), &nv, 8);
  std::memcpy(out.data() + 8, &nt, 8);
  std::memcpy(out.data() + 16, m.vertices.data(), nv * sizeof(glm::dvec3));
  std::memcpy(out.data() + 16 + nv * sizeof(glm::dvec3), m.triangles.data(), nt * sizeof(m.triangles[0]));
  return out;
}

TriangleMesh deserializeMesh(const std::string& bytes, const std::string& file) {
  uint64_t nv = 0, nt = 0;
  if (bytes.size() >= 16) {
    std::memcpy(&nv, bytes.data(), 8);
    std::memcpy(&nt, bytes.data() + 8, 8);
  }
  TriangleMesh m;
  if (bytes.size() < 16 || nv > bytes.size() || nt > bytes.size() ||
      bytes.size() != 16 + nv * sizeof(glm::dvec3) + nt * sizeof(m.triangles[0]))
    throw InputError(file, "VTK", "the reader process sent a truncated mesh");
  m.vertices.resize(nv);
  m.triangles.resize(nt);
  std::memcpy(m.vertices.data(), bytes.data() + 16, nv * sizeof(glm::dvec3));
  std::memcpy(m.triangles.data(), bytes.data() + 16 + nv * sizeof(glm::dvec3), nt * sizeof(m.triangles[0]));
  return m;
}

// VTK's PLY, legacy and XML readers crash on some corrupt files (the legacy reader
// dereferences null in vtkDataReader::ReadString, found by the mesh fuzzer): they run in a
// reader process like GDCM (io/isolated.h).
TriangleMesh readThroughVtk(const std::string& file) {
  IsolationLimits limits;
  limits.secondsPerItem = 120.0;
  limits.field = "VTK";
  const auto r = runIsolated(
      1, [&](size_t) { return serializeMesh(vtkbridge::readPolyMesh(file)); }, limits);
  if (!r[0].ok) throw InputError(file, r[0].field, r[0].problem);
  return deserializeMesh(r[0].data, file);
}

}  // namespace

TriangleMesh readMeshFile(const std::filesystem::path& path) {
  const std::string n = lowerName(path);
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) throw InputError(file, "file", "does not exist");
  TriangleMesh mesh;
  if (endsWith(n, ".stl"))
    mesh = readStl(path);
  else if (endsWith(n, ".obj"))
    mesh = readObj(path);
  else if (endsWith(n, ".off"))
    mesh = readOff(path);
  else if (endsWith(n, ".ply") || endsWith(n, ".vtk") || endsWith(n, ".vtp"))
    mesh = readThroughVtk(file);
  else
    throw InputError(file, "extension", "not a mesh format (.stl .obj .ply .off .vtk .vtp)");
  validateMesh(mesh, file);
  return mesh;
}

void writeMeshFile(const std::filesystem::path& path, const TriangleMesh& mesh) {
  validateMesh(mesh, path.string());
  const std::string n = lowerName(path);
  if (endsWith(n, ".stl")) return writeFileAtomically(path, stlBytes(mesh));
  if (endsWith(n, ".obj") || endsWith(n, ".off")) {
    const std::string t = textBytes(mesh, endsWith(n, ".obj"));
    return writeFileAtomically(path, std::vector<uint8_t>(t.begin(), t.end()));
  }
  if (endsWith(n, ".ply") || endsWith(n, ".vtp")) {
    // VTK writes in place: write a sibling, then rename it over the target.
    std::string name = path.filename().string();
    name.insert(0, 1, '.');
    name += ".tmp" + std::to_string(std::random_device{}()) + (endsWith(n, ".ply") ? ".ply" : ".vtp");
    const auto tmp = path.parent_path() / name;
    try {
      vtkbridge::writePolyMesh(tmp.string(), mesh);
      std::filesystem::rename(tmp, path);
    } catch (...) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw;
    }
    return;
  }
  throw InputError(path.string(), "extension", "cannot write this mesh format (.stl .obj .off .ply .vtp)");
}

}  // namespace incise
