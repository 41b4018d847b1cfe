# --- CPU reference and render core (lead) ---
add_executable(incise_render_core_tests reference_test.cpp mesh_intervals_test.cpp optical_model_test.cpp)
target_link_libraries(incise_render_core_tests PRIVATE incise_render_core incise_test_support GTest::gtest_main incise_warnings)
gtest_discover_tests(incise_render_core_tests DISCOVERY_TIMEOUT 60)
