# tests for io: one executable; real-data tests skip when ../shared/data is absent.
add_executable(incise_io_tests
  nifti_test.cpp
  nrrd_test.cpp
  labels_test.cpp
  mesh_test.cpp
  dicom_test.cpp
  bad_input_test.cpp
  real_data_test.cpp
  isolation_test.cpp
  dicom_assembly_test.cpp
  dicom_multiframe_test.cpp
  segmentation_nrrd_test.cpp
  gantry_tilt_test.cpp
)
target_include_directories(incise_io_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(incise_io_tests PRIVATE incise_io incise_test_support GTest::gtest_main ZLIB::ZLIB
  incise_warnings)
target_compile_definitions(incise_io_tests PRIVATE
  INCISE_FUZZ_REGRESSIONS="${PROJECT_SOURCE_DIR}/fuzz/regressions")
gtest_discover_tests(incise_io_tests TEST_PREFIX "io." DISCOVERY_TIMEOUT 60)
