# segmentation: clip geometry from segments (meshes, signed distance volumes), the
# procedural clip shapes and the phantom catalogue. cgal_bridge.cpp is the only file
# that sees CGAL types, vtk_filters.cpp the only one that sees VTK types.
add_library(incise_segmentation
  clip_shapes.cpp
  phantoms.cpp
  distance_transform.cpp
  sdf_volume.cpp
  label_to_mesh.cpp
  vtk_filters.cpp
  mesh_repair.cpp
  mesh_distance.cpp
  cgal_bridge.cpp
  geometry_cache.cpp
)
target_link_libraries(incise_segmentation PUBLIC incise_io PRIVATE incise_warnings Threads::Threads
  CGAL::CGAL VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersGeneral)
# VTK's object factories (none of the filters used needs a rendering override, but the
# modules' auto-init keeps VTK's own checks quiet).
vtk_module_autoinit(TARGETS incise_segmentation MODULES VTK::CommonCore VTK::CommonDataModel
  VTK::FiltersCore VTK::FiltersGeneral)
# CGAL is header-only and slow to compile: it stays in cgal_bridge.cpp alone.
