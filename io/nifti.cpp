#include "io/nifti.h"

#include <cmath>
#include <random>
#include <set>
#include <sstream>

#include "io/error.h"
#include "io/hounsfield.h"
#include "io/image_write.h"
#include "io/label_table.h"
#include "io/load_support.h"
#include "io/nifti_header.h"
#include "io/vtk_bridge.h"

namespace incise {
namespace {

constexpr int kIntentLabel = 1002;  // NIFTI_INTENT_LABEL

// RAS+ (NIfTI) -> LPS (DICOM, the project's frame): x and y change sign.
const glm::dmat4 kRasToLps =
    glm::dmat4(glm::dvec4(-1, 0, 0, 0), glm::dvec4(0, -1, 0, 0), glm::dvec4(0, 0, 1, 0), glm::dvec4(0, 0, 0, 1));

bool hasShear(const glm::dmat4& m) {
  glm::dvec3 c[3] = {glm::dvec3(m[0]), glm::dvec3(m[1]), glm::dvec3(m[2])};
  for (auto& v : c) {
    const double l = glm::length(v);
    if (!(l > 0.0) || !std::isfinite(l)) return true;
    v /= l;
  }
  return std::abs(glm::dot(c[0], c[1])) > 1e-4 || std::abs(glm::dot(c[0], c[2])) > 1e-4 ||
         std::abs(glm::dot(c[1], c[2])) > 1e-4;
}

Grid gridFromRasAffine(const glm::dmat4& indexToRas, const glm::ivec3& dims) {
  const glm::dmat4 a = kRasToLps * indexToRas;
  Grid g;
  g.dims = dims;
  for (int c = 0; c < 3; ++c) {
    const glm::dvec3 axis(a[c]);
    g.spacing[c] = glm::length(axis);
    g.direction[c] = g.spacing[c] > 0.0 ? axis / g.spacing[c] : axis;
  }
  g.origin = glm::dvec3(a[3]);
  return g;
}

// The header checks that must pass before VTK allocates anything.
NiftiHeader checkedHeader(const std::string& file) {
  NiftiHeader hdr = readNiftiHeader(file);
  const uint64_t bytes = hdr.voxelBytes();
  checkImageSize(file, "dim", bytes);
  const uint64_t payload = niftiPayloadBytes(file);
  const uint64_t needed = uint64_t(hdr.voxOffset) + bytes;
  if (payload != 0 && needed < (uint64_t(1) << 32) && payload < needed)
    throw InputError(
        file, "voxel data",
        "truncated: the header needs " + std::to_string(needed) + " bytes, the file holds " + std::to_string(payload));
  return hdr;
}

Grid chooseGrid(const vtkbridge::NiftiImage& img, const std::string& file, const LoadOptions& options) {
  glm::dmat4 affine(1.0);
  if (img.sformIndexToRas && !hasShear(*img.sformIndexToRas)) {
    affine = *img.sformIndexToRas;
  } else if (img.qformIndexToRas) {
    if (img.sformIndexToRas) addNote(options, file, "sform has shear; using the qform (rotation only)");
    affine = *img.qformIndexToRas;
  } else if (img.sformIndexToRas) {
    throw InputError(file, "srow_x/y/z",
                     "the sform has shear and there is no qform: cannot place it on an orthogonal grid");
  } else {
    addNote(options, file, "no qform or sform: pixdim scaling only, axes taken as RAS");
    for (int a = 0; a < 3; ++a) affine[a][a] = img.pixdim[a];
  }
  Grid g = gridFromRasAffine(affine, img.dims);
  g.validate(file);
  return g;
}

vtkbridge::NiftiImage decode(const std::string& file, const LoadOptions& options) {
  vtkbridge::NiftiImage img = vtkbridge::readNifti(file);
  if (img.components != 1)
    throw InputError(
        file, "dim[5]",
        "expected one scalar per voxel, got " + std::to_string(img.components) + " components (vector or RGB image)");
  if (img.timePoints > 1)
    addNote(options, file, std::to_string(img.timePoints) + " time points: only the first is loaded");
  if (img.lossyConversion) addNote(options, file, img.fileType + " voxels narrowed to 32 bits");
  if (img.slope == 0.0) {  // NIfTI: scl_slope 0 means "no scaling"
    img.slope = 1.0;
    img.intercept = 0.0;
  }
  return img;
}

std::string tempSibling(const std::filesystem::path& path, bool gz) {
  std::filesystem::path dir = path.parent_path();
  std::string name = path.filename().string();
  name.insert(0, 1, '.');
  name += ".tmp" + std::to_string(std::random_device{}());
  return (dir / (name + (gz ? ".nii.gz" : ".nii"))).string();
}

void writeAtomically(const std::filesystem::path& path, const glm::ivec3& dims, const VoxelBuffer& voxels,
                     const Grid& grid, double slope, double intercept) {
  const std::string lower = lowerName(path);
  if (!endsWith(lower, ".nii") && !endsWith(lower, ".nii.gz"))
    throw InputError(path.string(), "output", "expected a .nii or .nii.gz file name");
  const std::string tmp = tempSibling(path, endsWith(lower, ".gz"));
  try {
    vtkbridge::writeNifti(tmp, dims, voxels, glm::inverse(kRasToLps) * grid.indexToWorld(), slope, intercept);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(path.string(), "output", "cannot move into place: " + ec.message());
  }
}

}  // namespace

Volume readNiftiVolume(const std::filesystem::path& path, const LoadOptions& options) {
  const std::string file = path.string();
  const NiftiHeader hdr = checkedHeader(file);
  vtkbridge::NiftiImage img = decode(file, options);
  const Grid grid = chooseGrid(img, file, options);
  Volume v(grid, std::move(img.voxels), img.slope, img.intercept);
  v.checkFinite(file);
  recogniseHounsfield(v, {"", hdr.description + (hdr.intentName.empty() ? "" : " " + hdr.intentName)});
  return v;
}

LabelMap readNiftiLabels(const std::filesystem::path& path, const LoadOptions& options) {
  const std::string file = path.string();
  const NiftiHeader hdr = checkedHeader(file);
  vtkbridge::NiftiImage img = decode(file, options);
  LabelMap lm;
  lm.grid = chooseGrid(img, file, options);
  const double slope = img.slope, inter = img.intercept;
  lm.labels = std::visit(
      [&](const auto& v) {
        std::vector<int32_t> out(v.size());
        for (size_t i = 0; i < v.size(); ++i) {
          const double x = double(v[i]) * slope + inter;
          if (!std::isfinite(x) || x != std::round(x) || std::abs(x) > 2147483647.0)
            throw InputError(
                file, "voxel data",
                "voxel " + std::to_string(i) + " holds " + std::to_string(x) + ": a label map needs integer values");
          out[i] = int32_t(x);
        }
        return out;
      },
      img.voxels);
  for (const auto& ext : hdr.extensions)
    if (ext.data.find("<LabelTable") != std::string::npos) lm.table = parseCaretLabelTable(ext.data);
  if (auto sidecar = findSidecarLabelTable(path))
    for (auto& [value, info] : readLabelTableFile(*sidecar)) lm.table[value] = info;
  finishLabelMap(lm, file, options);
  return lm;
}

bool niftiLooksLikeLabels(const std::filesystem::path& path) {
  NiftiHeader hdr;
  try {
    hdr = readNiftiHeader(path.string());
  } catch (const InputError&) {
    return false;
  }
  const bool integer = hdr.datatype == 2 || hdr.datatype == 4 || hdr.datatype == 8 || hdr.datatype == 256 ||
                       hdr.datatype == 512 || hdr.datatype == 768;
  if (!integer) return hdr.intentCode == kIntentLabel;
  if (hdr.intentCode == kIntentLabel) return true;
  for (const auto& ext : hdr.extensions)
    if (ext.data.find("<LabelTable") != std::string::npos) return true;
  return findSidecarLabelTable(path).has_value();
}

void saveNifti(const std::filesystem::path& path, const Volume& volume) {
  volume.grid().validate(path.string());
  writeAtomically(path, volume.grid().dims, volume.voxels(), volume.grid(), volume.rescaleSlope(),
                  volume.rescaleIntercept());
}

void saveNifti(const std::filesystem::path& path, const LabelMap& labels) {
  labels.grid.validate(path.string());
  INCISE_CHECK(labels.labels.size() == labels.grid.voxelCount(), "label buffer does not match its grid");
  int32_t lo = 0, hi = 0;
  for (int32_t l : labels.labels) {
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
  VoxelBuffer voxels;
  if (lo >= 0 && hi <= 255)
    voxels = std::vector<uint8_t>(labels.labels.begin(), labels.labels.end());
  else if (lo >= -32768 && hi <= 32767)
    voxels = std::vector<int16_t>(labels.labels.begin(), labels.labels.end());
  else
    voxels = labels.labels;
  writeAtomically(path, labels.grid.dims, voxels, labels.grid, 1.0, 0.0);
  if (!labels.table.empty()) {
    const std::string text = formatLabelTableTsv(labels.table, "label table of " + path.filename().string());
    writeFileAtomically(path.parent_path() / (imageStem(path) + ".labels.tsv"),
                        std::vector<uint8_t>(text.begin(), text.end()));
  }
}

}  // namespace incise
