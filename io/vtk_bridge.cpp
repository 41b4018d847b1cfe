// The only file that sees VTK types (see vtk_bridge.h).
#include "io/vtk_bridge.h"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNIFTIImageHeader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkNew.h>
#include <vtkPLYReader.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "io/error.h"

namespace incise::vtkbridge {
namespace {

// Collects VTK error messages instead of letting VTK print them; an observer on the
// algorithm and one on its executive catch both kinds of failure.
class ErrorCatcher {
 public:
  explicit ErrorCatcher(vtkAlgorithm* algorithm) {
    callback_->SetCallback(&ErrorCatcher::onError);
    callback_->SetClientData(this);
    algorithm->AddObserver(vtkCommand::ErrorEvent, callback_);
    algorithm->AddObserver(vtkCommand::WarningEvent, callback_);
    algorithm->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, callback_);
  }
  bool failed() const { return !errors_.empty(); }
  std::string message() const { return errors_.empty() ? std::string("unknown VTK error") : errors_; }

 private:
  static void onError(vtkObject*, unsigned long event, void* client, void* data) {
    if (event != vtkCommand::ErrorEvent) return;  // warnings are swallowed, not fatal
    auto* self = static_cast<ErrorCatcher*>(client);
    std::string msg = data ? static_cast<const char*>(data) : "";
    // VTK messages start with "ERROR: In file, line N\nvtkClass (0x...): text": keep the text.
    if (auto colon = msg.find("): "); colon != std::string::npos) msg = msg.substr(colon + 3);
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    if (self->errors_.empty()) self->errors_ = msg;
  }
  vtkNew<vtkCallbackCommand> callback_;
  std::string errors_;
};

glm::dmat4 toGlm(const vtkMatrix4x4* m) {
  glm::dmat4 r(1.0);
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) r[col][row] = m->GetElement(row, col);
  return r;
}

template <typename Out, typename In>
std::vector<Out> copyAs(const In* src, size_t n) {
  std::vector<Out> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = Out(src[i]);
  return out;
}

// 32/64-bit integers beyond int32 and doubles have no exact Volume type: narrow them.
template <typename In>
VoxelBuffer wideIntegers(const In* src, size_t n, bool& lossy) {
  bool fits = true;
  for (size_t i = 0; i < n && fits; ++i)
    fits = src[i] >= In(std::numeric_limits<int32_t>::min()) &&
           double(src[i]) <= double(std::numeric_limits<int32_t>::max());
  if (fits) return copyAs<int32_t>(src, n);
  lossy = true;
  return copyAs<float>(src, n);
}

VoxelBuffer convertScalars(vtkImageData* image, size_t n, std::string& type, bool& lossy) {
  void* p = image->GetScalarPointer();
  switch (image->GetScalarType()) {
    case VTK_UNSIGNED_CHAR:
      type = "uint8";
      return copyAs<uint8_t>(static_cast<uint8_t*>(p), n);
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
      type = "int8";
      return copyAs<int16_t>(static_cast<int8_t*>(p), n);
    case VTK_SHORT:
      type = "int16";
      return copyAs<int16_t>(static_cast<int16_t*>(p), n);
    case VTK_UNSIGNED_SHORT:
      type = "uint16";
      return copyAs<uint16_t>(static_cast<uint16_t*>(p), n);
    case VTK_INT:
      type = "int32";
      return copyAs<int32_t>(static_cast<int32_t*>(p), n);
    case VTK_UNSIGNED_INT:
      type = "uint32";
      return wideIntegers(static_cast<uint32_t*>(p), n, lossy);
    case VTK_LONG:
    case VTK_LONG_LONG:
      type = "int64";
      return wideIntegers(static_cast<int64_t*>(p), n, lossy);
    case VTK_UNSIGNED_LONG:
    case VTK_UNSIGNED_LONG_LONG:
      type = "uint64";
      return wideIntegers(static_cast<uint64_t*>(p), n, lossy);
    case VTK_FLOAT:
      type = "float32";
      return copyAs<float>(static_cast<float*>(p), n);
    case VTK_DOUBLE:
      type = "float64";
      lossy = true;
      return copyAs<float>(static_cast<double*>(p), n);
    default:
      break;
  }
  type = image->GetScalarTypeAsString();
  return {};
}

template <typename T>
void reverseSlices(std::vector<T>& v, const glm::ivec3& dims) {
  const size_t plane = size_t(dims.x) * size_t(dims.y);
  for (int k = 0; k < dims.z / 2; ++k)
    std::swap_ranges(v.begin() + std::ptrdiff_t(size_t(k) * plane), v.begin() + std::ptrdiff_t(size_t(k + 1) * plane),
                     v.begin() + std::ptrdiff_t(size_t(dims.z - 1 - k) * plane));
}

}  // namespace

NiftiImage readNifti(const std::string& path) {
  vtkNew<vtkNIFTIImageReader> reader;
  ErrorCatcher errors(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  if (errors.failed() || reader->GetErrorCode() != 0)
    throw InputError(path, "voxel data", "cannot decode: " + errors.message());
  vtkImageData* image = reader->GetOutput();
  NiftiImage out;
  int d[3];
  image->GetDimensions(d);
  out.dims = {d[0], d[1], d[2]};
  out.components = image->GetNumberOfScalarComponents();
  out.timePoints = std::max(1, reader->GetTimeDimension());
  if (out.components != 1) return out;  // the caller reports it with the file's context
  const size_t n = size_t(d[0]) * size_t(d[1]) * size_t(d[2]);
  out.voxels = convertScalars(image, n, out.fileType, out.lossyConversion);
  if (std::visit([](const auto& v) { return v.size(); }, out.voxels) != n)
    throw InputError(path, "datatype", "unsupported NIfTI data type " + out.fileType);

  // VTK data coordinates are origin + spacing * index; its matrices map them to RAS.
  double s[3], o[3];
  image->GetSpacing(s);
  image->GetOrigin(o);
  glm::dmat4 dataFromIndex(1.0);
  for (int a = 0; a < 3; ++a) {
    dataFromIndex[a][a] = s[a];
    dataFromIndex[3][a] = o[a];
  }
  vtkNIFTIImageHeader* header = reader->GetNIFTIHeader();
  if (header->GetQFormCode() > 0 && reader->GetQFormMatrix())
    out.qformIndexToRas = toGlm(reader->GetQFormMatrix()) * dataFromIndex;
  if (header->GetSFormCode() > 0 && reader->GetSFormMatrix())
    out.sformIndexToRas = toGlm(reader->GetSFormMatrix()) * dataFromIndex;
  // VTK reverses the slices of a file with qfac = -1 (to keep its index frame right-
  // handed). Undo that so voxel (i, j, k) here is voxel (i, j, k) of the file, as every
  // other NIfTI tool numbers it.
  if (reader->GetQFac() < 0.0) {
    std::visit([&](auto& v) { reverseSlices(v, out.dims); }, out.voxels);
    glm::dmat4 fileToVtk(1.0);
    fileToVtk[2][2] = -1.0;
    fileToVtk[3][2] = double(out.dims.z - 1);
    if (out.qformIndexToRas) *out.qformIndexToRas = *out.qformIndexToRas * fileToVtk;
    if (out.sformIndexToRas) *out.sformIndexToRas = *out.sformIndexToRas * fileToVtk;
  }
  out.pixdim = {s[0], s[1], s[2]};
  out.slope = reader->GetRescaleSlope();
  out.intercept = reader->GetRescaleIntercept();
  return out;
}

void writeNifti(const std::string& path, const glm::ivec3& dims, const VoxelBuffer& voxels,
                const glm::dmat4& indexToRas, double slope, double intercept) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims.x, dims.y, dims.z);
  glm::dmat3 axes(indexToRas);
  double spacing[3];
  for (int a = 0; a < 3; ++a) {
    spacing[a] = glm::length(axes[a]);
    axes[a] /= spacing[a];
  }
  image->SetSpacing(spacing);
  image->SetOrigin(0.0, 0.0, 0.0);
  // A mirrored grid (negative determinant) is written as VTK expects it: slices reversed
  // in memory with a right-handed matrix and qfac = -1, so the file keeps our slice order.
  const bool mirrored = glm::determinant(axes) < 0.0;
  glm::dmat4 vtkIndexToRas = indexToRas;
  if (mirrored) {
    vtkIndexToRas[3] += indexToRas[2] * double(dims.z - 1);
    vtkIndexToRas[2] = -indexToRas[2];
    axes[2] = -axes[2];
  }
  std::visit(
      [&](const auto& buffer) {
        using T = typename std::decay_t<decltype(buffer)>::value_type;
        std::vector<T> v = buffer;
        if (mirrored) reverseSlices(v, dims);
        int type = VTK_UNSIGNED_CHAR;
        if constexpr (std::is_same_v<T, int16_t>) type = VTK_SHORT;
        if constexpr (std::is_same_v<T, uint16_t>) type = VTK_UNSIGNED_SHORT;
        if constexpr (std::is_same_v<T, int32_t>) type = VTK_INT;
        if constexpr (std::is_same_v<T, float>) type = VTK_FLOAT;
        image->AllocateScalars(type, 1);
        std::memcpy(image->GetScalarPointer(), v.data(), v.size() * sizeof(T));
      },
      voxels);
  vtkNew<vtkMatrix4x4> m;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) m->SetElement(row, col, axes[col][row]);
    m->SetElement(row, 3, vtkIndexToRas[3][row]);
  }
  vtkNew<vtkNIFTIImageWriter> writer;
  ErrorCatcher errors(writer);
  writer->SetInputData(image);
  writer->SetFileName(path.c_str());
  writer->SetSFormMatrix(m);
  writer->SetQFormMatrix(m);
  if (mirrored) writer->SetQFac(-1.0);
  writer->SetRescaleSlope(slope);
  writer->SetRescaleIntercept(intercept);
  writer->SetDescription("incise");
  writer->Write();
  if (errors.failed() || writer->GetErrorCode() != 0)
    throw InputError(path, "output", "NIfTI write failed: " + errors.message());
}

TriangleMesh readPolyMesh(const std::string& path) {
  const std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : path;
  vtkSmartPointer<vtkAlgorithm> reader;
  if (ext == ".ply") {
    auto r = vtkSmartPointer<vtkPLYReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  } else if (ext == ".vtp") {
    auto r = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  } else {
    auto r = vtkSmartPointer<vtkPolyDataReader>::New();
    r->SetFileName(path.c_str());
    reader = r;
  }
  ErrorCatcher errors(reader);
  vtkNew<vtkTriangleFilter> triangulate;
  ErrorCatcher triangulateErrors(triangulate);
  triangulate->SetInputConnection(reader->GetOutputPort());
  triangulate->PassVertsOff();
  triangulate->PassLinesOff();
  triangulate->Update();
  if (errors.failed() || reader->GetErrorCode() != 0)
    throw InputError(path, "mesh", "cannot read: " + errors.message());
  vtkPolyData* poly = triangulate->GetOutput();
  TriangleMesh mesh;
  if (!poly || !poly->GetPoints()) return mesh;
  const vtkIdType np = poly->GetNumberOfPoints();
  mesh.vertices.resize(size_t(np));
  for (vtkIdType i = 0; i < np; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    mesh.vertices[size_t(i)] = {p[0], p[1], p[2]};
  }
  vtkCellArray* polys = poly->GetPolys();
  vtkNew<vtkIdList> ids;
  for (polys->InitTraversal(); polys->GetNextCell(ids);) {
    if (ids->GetNumberOfIds() != 3) continue;
    mesh.triangles.push_back({uint32_t(ids->GetId(0)), uint32_t(ids->GetId(1)), uint32_t(ids->GetId(2))});
  }
  return mesh;
}

void writePolyMesh(const std::string& path, const TriangleMesh& mesh) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(mesh.vertices.size()));
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    points->SetPoint(vtkIdType(i), mesh.vertices[i].x, mesh.vertices[i].y, mesh.vertices[i].z);
  vtkNew<vtkCellArray> cells;
  for (const auto& t : mesh.triangles) {
    const vtkIdType ids[3] = {vtkIdType(t[0]), vtkIdType(t[1]), vtkIdType(t[2])};
    cells->InsertNextCell(3, ids);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetPolys(cells);
  const bool ply = path.size() >= 4 && path.substr(path.size() - 4) == ".ply";
  auto write = [&](auto* writer) {
    ErrorCatcher errors(writer);
    writer->SetFileName(path.c_str());
    writer->SetInputData(poly);
    writer->Write();
    if (errors.failed() || writer->GetErrorCode() != 0)
      throw InputError(path, "output", "mesh write failed: " + errors.message());
  };
  if (ply) {
    vtkNew<vtkPLYWriter> w;
    w->SetFileTypeToBinary();
    write(w.Get());
  } else {
    vtkNew<vtkXMLPolyDataWriter> w;
    write(w.Get());
  }
}

}  // namespace incise::vtkbridge
