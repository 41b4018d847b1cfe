# One test executable per library; GL tests run headless on OSMesa (llvmpipe).
include(GoogleTest)
add_subdirectory(support)
add_subdirectory(io)
add_subdirectory(segmentation)
add_subdirectory(render)
add_subdirectory(app)
if(INCISE_WITH_GLFW)
  add_subdirectory(viewer)
endif()
add_subdirectory(study)

# The tree stays in one style: every tracked C++ file as clang-format writes it (.clang-format).
find_program(INCISE_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(INCISE_CLANG_FORMAT)
  add_test(NAME format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/format.sh --check)
  set_tests_properties(format PROPERTIES LABELS "style")
endif()
