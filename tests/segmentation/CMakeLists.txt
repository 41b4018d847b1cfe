# tests for segmentation
add_executable(incise_segmentation_tests
  test_distance_transform.cpp
  test_label_to_mesh.cpp
  test_mesh_distance.cpp
  test_clip_shapes.cpp
  test_sdf_volume.cpp
  test_real_data.cpp
  test_mesh_repair.cpp
)
target_link_libraries(incise_segmentation_tests PRIVATE incise_segmentation incise_test_support
  GTest::gtest_main incise_warnings)
gtest_discover_tests(incise_segmentation_tests DISCOVERY_TIMEOUT 60)
