# One test executable per library; GL tests run headless on OSMesa (llvmpipe).
include(GoogleTest)
add_subdirectory(support)
add_subdirectory(io)
add_subdirectory(segmentation)
add_subdirectory(render)
add_subdirectory(app)
add_subdirectory(study)
