// Format dispatch by path, label resampling and mesh entry points (see load.h).
#include "io/load.h"

#include <cmath>
#include <sstream>

#include "io/dicom_series.h"
#include "io/error.h"
#include "io/grid_mapping.h"
#include "io/load_support.h"
#include "io/mesh_files.h"
#include "io/nifti.h"
#include "io/nrrd.h"

namespace incise {
namespace {

enum class Format { Dicom, Nifti, Nrrd, Mesh, Unknown };

Format formatOf(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path)) return Format::Dicom;
  const std::string n = lowerName(path);
  if (endsWith(n, ".nii") || endsWith(n, ".nii.gz")) return Format::Nifti;
  if (endsWith(n, ".nrrd") || endsWith(n, ".nhdr")) return Format::Nrrd;
  if (isMeshPath(path)) return Format::Mesh;
  if (endsWith(n, ".dcm") || endsWith(n, ".ima") || isDicomFile(path)) return Format::Dicom;
  return Format::Unknown;
}

void requireExists(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "file", "does not exist");
}

}  // namespace

Volume loadVolume(const std::filesystem::path& path, const LoadOptions& options) {
  requireExists(path);
  switch (formatOf(path)) {
    case Format::Dicom:
      return readDicomSeries(path, options);
    case Format::Nifti:
      return readNiftiVolume(path, options);
    case Format::Nrrd:
      return readNrrdVolume(path, options);
    case Format::Mesh:
      throw InputError(path.string(), "format", "is a mesh, not a volume");
    case Format::Unknown:
      break;
  }
  throw InputError(path.string(), "format",
                   "unknown volume format (expected a DICOM folder or file, .nii, .nii.gz, .nrrd, .nhdr)");
}

LabelMap loadLabelMap(const std::filesystem::path& path, const LoadOptions& options) {
  requireExists(path);
  switch (formatOf(path)) {
    case Format::Nifti:
      return readNiftiLabels(path, options);
    case Format::Nrrd:
      return readNrrdLabels(path, options);
    case Format::Dicom:
      return readDicomSegmentation(path, options);
    default:
      break;
  }
  throw InputError(path.string(), "format",
                   "unknown label map format (expected .nii, .nii.gz, .nrrd, .seg.nrrd, DICOM SEG)");
}

bool looksLikeLabelMap(const std::filesystem::path& path) {
  switch (formatOf(path)) {
    case Format::Nifti:
      return niftiLooksLikeLabels(path);
    case Format::Nrrd:
      return nrrdLooksLikeLabels(path);
    case Format::Dicom:
      return dicomLooksLikeLabels(path);
    default:
      return false;
  }
}

bool looksLikeMesh(const std::filesystem::path& path) { return isMeshPath(path); }

LabelMap resampleLabelsOnto(const LabelMap& labels, const Grid& target, const std::string& file, std::string* report) {
  if (labels.grid.sameAs(target)) {
    if (report) *report = "label map already on the volume grid";
    return labels;
  }
  const double covered = overlapFraction(labels.grid, target);
  if (covered <= 0.0)
    throw InputError(file, "grid",
                     "the label map does not overlap the volume: labels " + labels.grid.describe() + "; volume " +
                         target.describe());
  LabelMap out;
  out.grid = target;
  out.table = labels.table;
  out.labels.assign(target.voxelCount(), 0);
  const glm::dmat4 toSource = labels.grid.worldToIndex() * target.indexToWorld();
  for (int k = 0; k < target.dims.z; ++k)
    for (int j = 0; j < target.dims.y; ++j)
      for (int i = 0; i < target.dims.x; ++i) {
        const glm::dvec3 s(toSource * glm::dvec4(i, j, k, 1.0));
        // Nearest neighbour; the small bias keeps exact half-way cases deterministic.
        const glm::ivec3 n(std::floor(s.x + 0.5 + 1e-9), std::floor(s.y + 0.5 + 1e-9), std::floor(s.z + 0.5 + 1e-9));
        if (glm::any(glm::lessThan(n, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(n, labels.grid.dims))) continue;
        out.labels[target.linearIndex(i, j, k)] = labels.at(n.x, n.y, n.z);
      }
  if (report) {
    std::ostringstream s;
    const auto exact = findIndexMapping(labels.grid, target);
    s << "label map resampled (nearest) from " << labels.grid.describe() << " onto the volume grid "
      << target.describe() << "; " << std::lround(covered * 100) << "% of the volume covered"
      << (exact ? " (voxel centres coincide: exact reindexing)" : "");
    *report = s.str();
  }
  return out;
}

TriangleMesh loadMesh(const std::filesystem::path& path) { return readMeshFile(path); }

TriangleMesh loadMesh(const std::filesystem::path& path, const glm::dmat4& transform) {
  TriangleMesh mesh = readMeshFile(path);
  mesh.transform(transform);
  validateMesh(mesh, path.string());
  return mesh;
}

void saveMesh(const std::filesystem::path& path, const TriangleMesh& mesh) { writeMeshFile(path, mesh); }

}  // namespace incise
