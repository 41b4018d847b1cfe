# tests for io: one executable; real-data tests skip when ../shared/data is absent.
add_executable(incise_io_tests
  io_test_util.cpp
  test_nifti.cpp
  test_nrrd.cpp
  test_labels.cpp
  test_mesh.cpp
  test_dicom.cpp
  test_bad_input.cpp
  test_real_data.cpp
  test_isolation.cpp
  test_dicom_assembly.cpp
)
target_include_directories(incise_io_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(incise_io_tests PRIVATE incise_io incise_test_support GTest::gtest_main ZLIB::ZLIB
  incise_warnings)
target_compile_definitions(incise_io_tests PRIVATE
  INCISE_FUZZ_REGRESSIONS="${PROJECT_SOURCE_DIR}/fuzz/regressions")
gtest_discover_tests(incise_io_tests TEST_PREFIX "io." DISCOVERY_TIMEOUT 60)
