# GL plumbing (context backends, loader, handles, programs) lives here.
# No target links libGL/libOpenGL: every entry point comes from the context's
# GetProcAddress (gl_functions.h). Each backend links only its platform library.

# The shaders of render/shaders/{common,ray,slice}/, embedded as a name -> source table (shader_sources.h).
set(INCISE_SHADER_DIR ${PROJECT_SOURCE_DIR}/render/shaders)
set(INCISE_SHADER_FILES
  # common/: shared by both GL renderers: fullscreen pass, optical model (5.1) and its hooks, depth peeling
  ${INCISE_SHADER_DIR}/common/units.glsl
  ${INCISE_SHADER_DIR}/common/fullscreen.vert
  ${INCISE_SHADER_DIR}/common/optical_model.glsl
  ${INCISE_SHADER_DIR}/common/step_alpha.glsl
  ${INCISE_SHADER_DIR}/common/classify_tf.glsl
  ${INCISE_SHADER_DIR}/common/classify_tagged.glsl
  ${INCISE_SHADER_DIR}/common/gradient_none.glsl
  ${INCISE_SHADER_DIR}/common/gradient_central.glsl
  ${INCISE_SHADER_DIR}/common/gradient_texture.glsl
  ${INCISE_SHADER_DIR}/common/shade_none.glsl
  ${INCISE_SHADER_DIR}/common/shade_phong.glsl
  ${INCISE_SHADER_DIR}/common/clip_surface_none.glsl
  ${INCISE_SHADER_DIR}/common/clip_surface_skin.glsl
  ${INCISE_SHADER_DIR}/common/clip_surface_impregnation.glsl
  ${INCISE_SHADER_DIR}/common/clip_surface_layer.glsl
  ${INCISE_SHADER_DIR}/common/clip_volume_normal.glsl
  ${INCISE_SHADER_DIR}/common/depth_peel.vert
  ${INCISE_SHADER_DIR}/common/depth_peel.frag
  ${INCISE_SHADER_DIR}/common/depth_fragments.frag
  ${INCISE_SHADER_DIR}/common/depth_resolve.frag
  # ray/: the ray caster: raycast.frag and its techniques' snippets
  ${INCISE_SHADER_DIR}/ray/raycast.frag
  ${INCISE_SHADER_DIR}/ray/ray_params.glsl
  ${INCISE_SHADER_DIR}/ray/bricks.glsl
  ${INCISE_SHADER_DIR}/ray/classify_tf.glsl
  ${INCISE_SHADER_DIR}/ray/classify_tagged.glsl
  ${INCISE_SHADER_DIR}/ray/clip_none.glsl
  ${INCISE_SHADER_DIR}/ray/clip_analytic.glsl
  ${INCISE_SHADER_DIR}/ray/clip_analytic_spans.glsl
  ${INCISE_SHADER_DIR}/ray/clip_depth_layers.glsl
  ${INCISE_SHADER_DIR}/ray/clip_voxel.glsl
  ${INCISE_SHADER_DIR}/ray/clip_parts.glsl
  ${INCISE_SHADER_DIR}/ray/clip_parts_none.glsl
  ${INCISE_SHADER_DIR}/ray/gradient_packed.glsl
  ${INCISE_SHADER_DIR}/ray/shade_phong.glsl
  # slice/: the slice renderer: slice.frag, the paper's slice techniques (3.1-3.6, 4) and their passes
  ${INCISE_SHADER_DIR}/slice/slice.vert
  ${INCISE_SHADER_DIR}/slice/slice.frag
  ${INCISE_SHADER_DIR}/slice/slice_params.glsl
  ${INCISE_SHADER_DIR}/slice/clip_surface_layer.frag
  ${INCISE_SHADER_DIR}/slice/clip_none.glsl
  ${INCISE_SHADER_DIR}/slice/clip_depth_test.glsl
  ${INCISE_SHADER_DIR}/slice/clip_depth_shift.glsl
  ${INCISE_SHADER_DIR}/slice/clip_inverse_z.glsl
  ${INCISE_SHADER_DIR}/slice/clip_shadow_test.glsl
  ${INCISE_SHADER_DIR}/slice/clip_multipass.glsl
  ${INCISE_SHADER_DIR}/slice/multipass_pairs.frag
  ${INCISE_SHADER_DIR}/slice/clip_voxel.glsl
  ${INCISE_SHADER_DIR}/slice/clip_faces.frag
  ${INCISE_SHADER_DIR}/slice/clip_entry_faces.glsl
  ${INCISE_SHADER_DIR}/slice/clip_layer_distance.glsl
  ${INCISE_SHADER_DIR}/slice/clip_face_normals.frag
  ${INCISE_SHADER_DIR}/slice/clip_faces_shifted.frag
  ${INCISE_SHADER_DIR}/slice/close_near_plane.frag
  ${INCISE_SHADER_DIR}/slice/inverse_z_mid_scale.frag
)
set(INCISE_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
incise_embed_shaders(${INCISE_SHADER_CPP} ${INCISE_SHADER_DIR} ${INCISE_SHADER_FILES})

add_library(incise_gl
  context.cpp
  osmesa_context.cpp
  gl_functions.cpp
  gl_util.cpp
  program.cpp
  shader_sources.cpp
  ${INCISE_SHADER_CPP}
)
target_link_libraries(incise_gl PUBLIC incise_io PRIVATE incise_warnings PkgConfig::OSMESA)
if(INCISE_WITH_GLFW)
  target_sources(incise_gl PRIVATE glfw_context.cpp)
  target_link_libraries(incise_gl PRIVATE PkgConfig::GLFW3)
  target_compile_definitions(incise_gl PRIVATE INCISE_WITH_GLFW)
endif()
if(INCISE_WITH_EGL)
  target_sources(incise_gl PRIVATE egl_context.cpp)
  target_link_libraries(incise_gl PRIVATE PkgConfig::EGL)
  target_compile_definitions(incise_gl PRIVATE INCISE_WITH_EGL)
endif()
