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
