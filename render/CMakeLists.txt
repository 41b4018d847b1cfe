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
  reference/layer_distance.cpp
  reference/same_representation.cpp
  reference/same_representation_slice.cpp
  slice/slice_stack.cpp
  feature_matrix.cpp
  clip/clip_volume.cpp
  clip/clip_resources.cpp
)
target_link_libraries(incise_render_core PUBLIC incise_segmentation incise_io PRIVATE incise_warnings Threads::Threads nlohmann_json::nlohmann_json)

add_subdirectory(gl)

# The GL renderers: common/ (what both share: the feature key, volume and transfer-function
# textures, the shading block, clip meshes and depth layers), ray/ (the ray caster, the
# production renderer, one file per technique) and slice/ (the paper's slice renderer and
# its techniques 3.1-3.6 and 4).
add_library(incise_render_gl
  common/feature_key.cpp
  common/gl_binding.cpp
  common/volume_textures.cpp
  common/bricks.cpp
  common/shading_block.cpp
  common/gpu_mesh.cpp
  common/depth_layers.cpp
  common/tagging_block.cpp
  ray/ray_renderer.cpp
  ray/techniques.cpp
  ray/analytic_clip.cpp
  ray/depth_clip.cpp
  ray/voxel_clip.cpp
  ray/tagging.cpp
  ray/shading.cpp
  ray/clip_parts.cpp
  slice/slice_renderer.cpp
  slice/slice_params.cpp
  slice/techniques.cpp
  slice/passes.cpp
  slice/single_boundary.cpp
  slice/two_pass.cpp
  slice/depth_shift.cpp
  slice/inverse_z.cpp
  slice/shadow_test.cpp
  slice/multipass.cpp
  slice/voxel.cpp
)
target_link_libraries(incise_render_gl PUBLIC incise_render_core incise_gl PRIVATE incise_warnings)
