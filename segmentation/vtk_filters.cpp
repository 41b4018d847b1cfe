// The only segmentation file that sees VTK types: discrete flying edges, windowed-sinc
// smoothing and quadric decimation.
#include "segmentation/vtk_filters.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkQuadricDecimation.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowedSincPolyDataFilter.h>

namespace incise::detail {
namespace {

TriangleMesh toMesh(vtkPolyData* pd) {
  TriangleMesh m;
  vtkPoints* pts = pd->GetPoints();
  if (!pts) return m;
  m.vertices.resize(size_t(pts->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i) {
    double p[3];
    pts->GetPoint(i, p);
    m.vertices[size_t(i)] = glm::dvec3(p[0], p[1], p[2]);
  }
  vtkCellArray* polys = pd->GetPolys();
  vtkNew<vtkIdList> ids;
  m.triangles.reserve(size_t(polys->GetNumberOfCells()));
  for (polys->InitTraversal(); polys->GetNextCell(ids);) {
    if (ids->GetNumberOfIds() != 3) continue;  // the triangle filter guarantees triangles
    m.triangles.push_back({uint32_t(ids->GetId(0)), uint32_t(ids->GetId(1)), uint32_t(ids->GetId(2))});
  }
  return m;
}

}  // namespace

TriangleMesh extractSmoothDecimate(const std::vector<uint8_t>& mask, glm::ivec3 dims, glm::dvec3 spacing,
                                   const MeshOptions& options, VtkSurfaceStats& stats) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims.x, dims.y, dims.z);
  image->SetSpacing(spacing.x, spacing.y, spacing.z);
  image->SetOrigin(0.0, 0.0, 0.0);
  vtkNew<vtkUnsignedCharArray> scalars;
  scalars->SetNumberOfTuples(vtkIdType(mask.size()));
  std::memcpy(scalars->GetPointer(0), mask.data(), mask.size());
  scalars->SetName("mask");
  image->GetPointData()->SetScalars(scalars);

  vtkNew<vtkDiscreteFlyingEdges3D> surface;
  surface->SetInputData(image);
  surface->SetValue(0, 1.0);
  surface->ComputeNormalsOff();
  surface->ComputeGradientsOff();
  surface->ComputeScalarsOff();
  surface->Update();
  vtkSmartPointer<vtkPolyData> pd = surface->GetOutput();
  stats.extracted = size_t(pd->GetNumberOfPolys());
  if (stats.extracted == 0) return {};

  if (options.smooth && options.smoothing > 0.0) {
    const double strength = std::clamp(options.smoothing, 0.0, 1.0);
    vtkNew<vtkWindowedSincPolyDataFilter> smoother;
    smoother->SetInputData(pd);
    smoother->SetNumberOfIterations(std::max(options.smoothingIterations, 1));
    smoother->SetPassBand(std::pow(10.0, -4.0 * strength));
    smoother->BoundarySmoothingOff();
    smoother->FeatureEdgeSmoothingOff();
    smoother->NonManifoldSmoothingOn();
    smoother->NormalizeCoordinatesOn();  // keeps the pass band independent of the size
    smoother->Update();
    // A segment of a few voxels has no staircase to remove: smoothing shrinks it toward
    // its centroid (a one-voxel octahedron collapses to a point). Keep the unsmoothed
    // surface when smoothing would lose more than a third of the enclosed volume.
    const double before = std::abs(toMesh(pd).signedVolume());
    const double after = std::abs(toMesh(smoother->GetOutput()).signedVolume());
    if (after >= (2.0 / 3.0) * before)
      pd = smoother->GetOutput();
    else
      stats.smoothingSkipped = true;
  }

  if (options.maxTriangles > 0 && size_t(pd->GetNumberOfPolys()) > options.maxTriangles) {
    vtkNew<vtkTriangleFilter> tri;
    tri->SetInputData(pd);
    tri->Update();
    vtkNew<vtkQuadricDecimation> decimate;
    decimate->SetInputData(tri->GetOutput());
    decimate->SetTargetReduction(1.0 - double(options.maxTriangles) / double(pd->GetNumberOfPolys()));
    decimate->VolumePreservationOn();
    decimate->Update();
    pd = decimate->GetOutput();
  }
  return toMesh(pd);
}

}  // namespace incise::detail
