# fuzz: the fuzz targets (fuzz_targets.cpp, one per parser), their regression test in the
# normal suite (every file of regressions/<target>/), and with INCISE_FUZZ=ON (clang++-14)
# one libFuzzer harness per target: fuzz_<target>. See docs/fuzzing.md and scripts/fuzz.sh.
# The scene parser lives in app/; its one file is compiled in here rather than linking the
# whole command line (and its GL renderers).
include(GoogleTest)
add_library(incise_fuzz_targets STATIC fuzz_targets.cpp ${PROJECT_SOURCE_DIR}/app/scene_file.cpp)
target_include_directories(incise_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(incise_fuzz_targets PUBLIC incise_render_core incise_io PRIVATE incise_warnings
  nlohmann_json::nlohmann_json)

set(INCISE_FUZZ_TARGETS nifti nrrd nhdr seg_nrrd dicom_file dicom_series dicom_frames mesh label_table scene transfer_function)

if(INCISE_FUZZ)
  add_custom_target(incise_fuzzers)
  foreach(t IN LISTS INCISE_FUZZ_TARGETS)
    add_executable(fuzz_${t} fuzz_main.cpp)
    target_compile_definitions(fuzz_${t} PRIVATE INCISE_FUZZ_TARGET="${t}")
    target_link_libraries(fuzz_${t} PRIVATE incise_fuzz_targets)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(incise_fuzzers fuzz_${t})
  endforeach()
else()
  add_executable(incise_fuzz_regression_tests fuzz_regressions_test.cpp)
  target_link_libraries(incise_fuzz_regression_tests PRIVATE incise_fuzz_targets GTest::gtest_main incise_warnings)
  target_compile_definitions(incise_fuzz_regression_tests PRIVATE
    INCISE_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/regressions")
  gtest_discover_tests(incise_fuzz_regression_tests TEST_PREFIX "fuzz." DISCOVERY_TIMEOUT 60)
endif()
