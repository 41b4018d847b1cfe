# render: the scene model, camera, transfer function, the CPU reference (reference/,
# no GL) and the GL renderers (gl/ and the renderer files). Nothing below render/
# includes GL; only render/gl and the GL renderer files do.
add_library(incise_render_core
  camera.cpp
  transfer_function.cpp
  scene.cpp
  render_report.cpp
  volume_data.cpp
  reference/reference_renderer.cpp
  reference/mesh_intervals.cpp
  clip/clip_volume.cpp
  clip/clip_resources.cpp
)
target_link_libraries(incise_render_core PUBLIC incise_segmentation incise_io PRIVATE incise_warnings Threads::Threads nlohmann_json::nlohmann_json)

add_subdirectory(gl)

# The GL ray caster (production renderer) and the shader variant key (features.h).
add_library(incise_render_gl
  features.cpp
  ray_renderer.cpp
  ray_clip_parts.cpp
  ray_shading_parts.cpp
  volume_textures.cpp
  gpu_mesh.cpp
  depth_layers.cpp
  slice_renderer.cpp
  clip/slice_techniques.cpp
)
target_link_libraries(incise_render_gl PUBLIC incise_render_core incise_gl PRIVATE incise_warnings)
