#pragma once
// Triangle mesh files. STL (ASCII and binary), OBJ and OFF are read and written here;
// PLY, legacy VTK and VTP go through VTK (vtk_bridge). Every mesh is checked on the way
// in: finite vertices, at least one triangle, indices in range.
#include <filesystem>

#include "io/triangle_mesh.h"

namespace incise {

TriangleMesh readMeshFile(const std::filesystem::path& path);
void writeMeshFile(const std::filesystem::path& path, const TriangleMesh& mesh);
// Throws InputError naming `file` for NaN/Inf vertices, no triangles, bad indices.
void validateMesh(const TriangleMesh& mesh, const std::string& file);
bool isMeshPath(const std::filesystem::path& path);

}  // namespace incise
