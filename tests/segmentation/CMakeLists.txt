# tests for segmentation
add_executable(incise_segmentation_tests
  distance_transform_test.cpp
  label_to_mesh_test.cpp
  mesh_distance_test.cpp
  clip_shapes_test.cpp
  sdf_volume_test.cpp
  real_data_test.cpp
  mesh_repair_test.cpp
  hard_cases_test.cpp
)
target_link_libraries(incise_segmentation_tests PRIVATE incise_segmentation incise_test_support
  GTest::gtest_main incise_warnings)
gtest_discover_tests(incise_segmentation_tests TEST_PREFIX "segmentation." DISCOVERY_TIMEOUT 60)
