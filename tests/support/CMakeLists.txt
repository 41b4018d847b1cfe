# Fixtures every test folder shares: image comparison, scratch files (io_test_util),
# mesh checks, the GL test context and phantom scenes (gl_test_env), running the CLI (cli_support).
add_library(incise_test_support image_compare.cpp io_test_util.cpp)
target_link_libraries(incise_test_support PUBLIC incise_io GTest::gtest PRIVATE ZLIB::ZLIB incise_warnings)
target_compile_definitions(incise_test_support PUBLIC
  INCISE_SHARED_DATA="${INCISE_SHARED_DATA}"
  INCISE_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output")
