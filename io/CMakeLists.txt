# io: the project's data model (Grid, Volume, LabelMap, TriangleMesh) and every file format.
# vtk_bridge.cpp (and the DICOM reader for GDCM) are the only files that see third-party types.
add_library(incise_io
  grid.cpp
  volume.cpp
  label_map.cpp
  triangle_mesh.cpp
  image_write.cpp
)
target_include_directories(incise_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(incise_io PUBLIC glm::glm PRIVATE incise_warnings PNG::PNG ZLIB::ZLIB)
