# benchmarks (Google Benchmark); each prints figures and ratios. One executable per
# library: incise_bench_<library>, from bench_<library>.cpp.
function(incise_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE benchmark::benchmark incise_warnings)
endfunction()

incise_add_benchmark(incise_bench_segmentation bench_segmentation.cpp)
target_link_libraries(incise_bench_segmentation PRIVATE incise_segmentation)

# Error versus frame time of every clipping technique (lead).
incise_add_benchmark(incise_bench_clipping bench_clipping.cpp)
target_link_libraries(incise_bench_clipping PRIVATE incise_render_gl)

# The GL ray caster's frame time per feature (llvmpipe, OSMesa).
incise_add_benchmark(incise_bench_render bench_render.cpp)
target_link_libraries(incise_bench_render PRIVATE incise_render_gl)

# The viewer's interaction frame time: TotalSegmentator CT, concave segment cut, shading,
# preview vs full quality at 512x512 (viewer helper).
if(TARGET incise_viewer)
  incise_add_benchmark(incise_bench_viewer bench_viewer.cpp)
  target_link_libraries(incise_bench_viewer PRIVATE incise_viewer)
  target_compile_definitions(incise_bench_viewer PRIVATE INCISE_SHARED_DATA="${INCISE_SHARED_DATA}")
endif()

# The scenes of Table 1, GL-free: shared by incise_bench_table1 and the VTK peer.
add_library(incise_bench_scenes STATIC table1_scenes.cpp)
target_include_directories(incise_bench_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(incise_bench_scenes PUBLIC incise_render_core PRIVATE incise_warnings)
target_compile_definitions(incise_bench_scenes PUBLIC INCISE_SHARED_DATA="${INCISE_SHARED_DATA}")

# The paper's Table 1 on real data, both GL renderers (prints Markdown; not a test).
add_executable(incise_bench_table1 bench_table1.cpp)
target_link_libraries(incise_bench_table1 PRIVATE incise_bench_scenes incise_render_gl incise_warnings)

# How frame time and one-time costs grow with image, volume, peel layers, segments.
add_executable(incise_bench_scaling bench_scaling.cpp)
target_link_libraries(incise_bench_scaling PRIVATE incise_bench_scenes incise_render_gl incise_warnings)

# The VTK peer (vtkGPUVolumeRayCastMapper, vtkFixedPointVolumeRayCastMapper): only where
# VTK's rendering modules are present; never linked into the product.
add_subdirectory(vtk_peer)

# Issue 11's combination table with both numbers (implementation and representation error);
# a plain program, prints Markdown (docs/feature-matrix.md).
add_executable(incise_bench_combinations bench_combinations.cpp)
target_link_libraries(incise_bench_combinations PRIVATE incise_render_gl incise_warnings)
