add_library(incise_test_support image_compare.cpp)
target_link_libraries(incise_test_support PUBLIC incise_io GTest::gtest PRIVATE incise_warnings)
target_compile_definitions(incise_test_support PUBLIC
  INCISE_SHARED_DATA="${INCISE_SHARED_DATA}"
  INCISE_TEST_OUTPUT="${CMAKE_BINARY_DIR}/test-output")
