# segmentation: clip geometry from segments (meshes, signed distance volumes), the
# procedural clip shapes and the phantom catalogue. cgal_bridge.cpp is the only file
# that sees CGAL types, vtk_filters.cpp the only one that sees VTK types.
add_library(incise_segmentation
  clip_shapes.cpp
  phantoms.cpp
  distance_transform.cpp
  sdf_volume.cpp
)
target_link_libraries(incise_segmentation PUBLIC incise_io PRIVATE incise_warnings Threads::Threads)
