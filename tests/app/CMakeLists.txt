add_executable(incise_app_tests scene_file_test.cpp cli_test.cpp cli_parser_test.cpp framing_test.cpp illustration_test.cpp real_data_render_test.cpp
  mesh_repair_cli_test.cpp)
target_link_libraries(incise_app_tests PRIVATE incise_cli incise_test_support GTest::gtest_main incise_warnings)
target_compile_definitions(incise_app_tests PRIVATE INCISE_EXE="$<TARGET_FILE:incise>")
add_dependencies(incise_app_tests incise)
gtest_discover_tests(incise_app_tests DISCOVERY_TIMEOUT 60)
