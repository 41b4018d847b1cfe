# --- CPU reference and render core (lead) ---
add_executable(incise_render_core_tests reference_test.cpp mesh_intervals_test.cpp optical_model_test.cpp
  hard_cases_reference_test.cpp gradient_precompute_test.cpp)
target_link_libraries(incise_render_core_tests PRIVATE incise_render_core incise_test_support GTest::gtest_main incise_warnings)
gtest_discover_tests(incise_render_core_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 60)

# ---- GL renderer tests (incise_render_gl_tests): OSMesa llvmpipe, headless ----------------
add_executable(incise_render_gl_tests
  gl_context_test.cpp
  gl_program_test.cpp
  gl_ray_renderer_test.cpp
  gl_ray_clip_test.cpp
  gl_ray_shading_test.cpp
  gl_ray_voxel_test.cpp
  gl_ray_voxel_levers_test.cpp
  gl_ray_speed_test.cpp
  gl_ray_effects_test.cpp
)
target_link_libraries(incise_render_gl_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
if(GLSLANG_VALIDATOR)
  target_compile_definitions(incise_render_gl_tests PRIVATE INCISE_GLSLANG_VALIDATOR="${GLSLANG_VALIDATOR}")
endif()
gtest_discover_tests(incise_render_gl_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)
# ---- end of GL renderer tests ---------------------------------------------------------------

# --- clipping pays only for what remains (issue 13, session 5): the one-interval, plane-only and planar
# impregnation layer variants against the programs without them, pixel for pixel ---
add_executable(incise_ray_clip_fast_tests gl_ray_clip_fast_test.cpp)
target_link_libraries(incise_ray_clip_fast_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_ray_clip_fast_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- what a pixel costs (issue 13, session 6): the footprint and ray-depth's layer walk against the programs
# without them, pixel for pixel ---
add_executable(incise_ray_pixel_cost_tests gl_ray_pixel_cost_test.cpp)
target_link_libraries(incise_ray_pixel_cost_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_ray_pixel_cost_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- the product renders as the bench does (issue 13, session 7): native-type textures by default for integer
# data, and the screen footprints of bounded analytic and voxel probes against the programs without them ---
add_executable(incise_ray_product_tests gl_ray_product_test.cpp)
target_link_libraries(incise_ray_product_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_ray_product_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- bricks beyond the 3D texture limit (issue 13): forced small limits against the unbricked image ---
add_executable(incise_ray_bricks_tests gl_ray_bricks_test.cpp)
target_link_libraries(incise_ray_bricks_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_ray_bricks_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- the lit samples' speed levers (issue 13, session 5): each lever against the reference and switched off ---
add_executable(incise_ray_shading_speed_tests gl_ray_shading_speed_test.cpp)
target_link_libraries(incise_ray_shading_speed_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_ray_shading_speed_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- lit frames (issue 13, session 6): the lit sample's levers against the renderer without them ---
add_executable(incise_ray_lit_tests gl_ray_lit_test.cpp)
target_link_libraries(incise_ray_lit_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_ray_lit_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- lit frames (issue 13, session 7): the lit sample levers and the opt-in gradient precisions ---
add_executable(incise_ray_lit7_tests gl_ray_lit7_test.cpp)
target_link_libraries(incise_ray_lit7_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_ray_lit7_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- depth layers in one draw (issue 13, session 6): against the peel, bit for bit, and frames of ray-depth and
# multipass with the layers built both ways ---
add_executable(incise_depth_layers_tests gl_depth_layers_test.cpp)
target_link_libraries(incise_depth_layers_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_depth_layers_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- clipping in moving frames (issue 13, session 7): the depth layers' lean draw against session 6's draw and the
# peel through a drag, bit for bit, and drag frames of ray-depth and multipass ---
add_executable(incise_clip_moving_tests gl_clip_moving_test.cpp)
target_link_libraries(incise_clip_moving_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_clip_moving_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- slice renderer and the paper's clipping techniques (lead) ---
add_executable(incise_slice_tests slice_clipping_test.cpp)
target_link_libraries(incise_slice_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main incise_warnings)
gtest_discover_tests(incise_slice_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)
# The slice renderer's speed levers, each against the renderer without levers (issue 13)
add_executable(incise_slice_speed_tests slice_speed_test.cpp)
target_link_libraries(incise_slice_speed_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main incise_warnings)
gtest_discover_tests(incise_slice_speed_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)
# Session 7's multipass levers (clip rectangle, pairs at once, pair tile ranges, surface layers in the sweep)
add_executable(incise_slice_sweep_tests slice_sweep_test.cpp)
target_link_libraries(incise_slice_sweep_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main incise_warnings)
gtest_discover_tests(incise_slice_sweep_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- hard cases of issue 11 (numerical stability): GL vs the reference, no NaN, repeatable ---
add_executable(incise_hard_cases_tests hard_cases_test.cpp)
target_link_libraries(incise_hard_cases_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_hard_cases_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- bit-identical renders (issue 10): the sample scenes and one scene per technique, byte for byte
# against tests/data/identical-render/manifest.sha256 (re-record with --record only for an intended change).
add_test(NAME identical_render
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-identical-render.sh $<TARGET_FILE:incise> ${CMAKE_BINARY_DIR}/identical-render)
set_tests_properties(identical_render PROPERTIES LABELS "gl;identical" TIMEOUT 900)

# --- the feature matrix (issue 11): a strength-3 covering array of the ray caster's scene
# features, GL against the same-representation reference (bound) and the exact one (printed).
add_executable(incise_feature_matrix_tests feature_matrix_test.cpp)
target_link_libraries(incise_feature_matrix_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
target_compile_definitions(incise_feature_matrix_tests PRIVATE INCISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  INCISE_EXE="$<TARGET_FILE:incise>")
add_dependencies(incise_feature_matrix_tests incise)
gtest_discover_tests(incise_feature_matrix_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "gl;matrix" TIMEOUT 900)

# --- the precomputed gradient texture read back against VolumeData::gradient (issue 13, one-time costs) ---
add_executable(incise_gradient_texture_tests gl_gradient_texture_test.cpp)
target_link_libraries(incise_gradient_texture_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_gradient_texture_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)

# --- the voxel distance walk (issue 13, session 6): late normals against the normals in the walk's loop ---
add_executable(incise_ray_voxel_walk_tests gl_ray_voxel_walk_test.cpp)
target_link_libraries(incise_ray_voxel_walk_tests PRIVATE incise_render_gl incise_test_support GTest::gtest_main
  incise_warnings)
gtest_discover_tests(incise_ray_voxel_walk_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)
