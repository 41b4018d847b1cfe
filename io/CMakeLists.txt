# io: the project's data model (Grid, Volume, LabelMap, TriangleMesh) and every file format.
# vtk_bridge.cpp (and dicom_gdcm.cpp for GDCM) are the only files that see third-party types.
add_library(incise_io
  grid.cpp
  volume.cpp
  label_map.cpp
  triangle_mesh.cpp
  image_write.cpp
  grid_mapping.cpp
  progress.cpp
  load.cpp
  load_support.cpp
  label_table.cpp
  nifti_header.cpp
  nifti.cpp
  nrrd.cpp
  segments.cpp
  mesh_files.cpp
  dicom_series.cpp
  dicom_assembly.cpp
  dicom_multiframe.cpp
  dicom_gdcm.cpp
  isolated.cpp
  hounsfield.cpp
  vtk_bridge.cpp
)
target_include_directories(incise_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(incise_io PUBLIC glm::glm PRIVATE incise_warnings PNG::PNG ZLIB::ZLIB incise_gdcm
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOImage VTK::IOGeometry
  VTK::IOLegacy VTK::IOPLY VTK::IOXML VTK::FiltersCore)
vtk_module_autoinit(TARGETS incise_io MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOImage
  VTK::IOGeometry VTK::IOLegacy VTK::IOPLY VTK::IOXML VTK::FiltersCore)
