# GL plumbing (context backends, loader, handles, programs) lives here.
# No target links libGL/libOpenGL: every entry point comes from the context's
# GetProcAddress (gl_functions.h). Each backend links only its platform library.

# The shaders of render/shaders/, embedded as a name -> source table (shader_sources.h).
set(INCISE_SHADER_DIR ${PROJECT_SOURCE_DIR}/render/shaders)
set(INCISE_SHADER_FILES
  ${INCISE_SHADER_DIR}/fullscreen.vert
  ${INCISE_SHADER_DIR}/raycast.frag
  ${INCISE_SHADER_DIR}/ray_params.glsl
  ${INCISE_SHADER_DIR}/classify_tf.glsl
  ${INCISE_SHADER_DIR}/clip_none.glsl
  ${INCISE_SHADER_DIR}/clip_analytic.glsl
  ${INCISE_SHADER_DIR}/clip_spans.glsl
  ${INCISE_SHADER_DIR}/clip_depth.glsl
  ${INCISE_SHADER_DIR}/clip_voxel_ray.glsl
  ${INCISE_SHADER_DIR}/classify_tagged.glsl
  ${INCISE_SHADER_DIR}/optical_model.glsl
  ${INCISE_SHADER_DIR}/gradient_none.glsl
  ${INCISE_SHADER_DIR}/gradient_central.glsl
  ${INCISE_SHADER_DIR}/gradient_texture.glsl
  ${INCISE_SHADER_DIR}/shade_none.glsl
  ${INCISE_SHADER_DIR}/shade_phong.glsl
  ${INCISE_SHADER_DIR}/clip_surface_none.glsl
  ${INCISE_SHADER_DIR}/clip_surface_skin.glsl
  ${INCISE_SHADER_DIR}/clip_surface_impregnation.glsl
  ${INCISE_SHADER_DIR}/clip_surface_layer.glsl
  # depth peeling and the slice renderer's techniques
  ${INCISE_SHADER_DIR}/peel.vert
  ${INCISE_SHADER_DIR}/peel.frag
  ${INCISE_SHADER_DIR}/depth_only.frag
  ${INCISE_SHADER_DIR}/shift_faces.frag
  ${INCISE_SHADER_DIR}/zmid_scale.frag
  ${INCISE_SHADER_DIR}/close_near.frag
  ${INCISE_SHADER_DIR}/clip_volume_normal.glsl
  ${INCISE_SHADER_DIR}/intervals.frag
  ${INCISE_SHADER_DIR}/slice.vert
  ${INCISE_SHADER_DIR}/slice.frag
  ${INCISE_SHADER_DIR}/slice_classify.glsl
  ${INCISE_SHADER_DIR}/slice_surface.frag
  ${INCISE_SHADER_DIR}/clip_slice_none.glsl
  ${INCISE_SHADER_DIR}/clip_depth_test.glsl
  ${INCISE_SHADER_DIR}/clip_depth_shift.glsl
  ${INCISE_SHADER_DIR}/clip_inverse_z.glsl
  ${INCISE_SHADER_DIR}/clip_shadow.glsl
  ${INCISE_SHADER_DIR}/clip_interval.glsl
  ${INCISE_SHADER_DIR}/clip_voxel.glsl
)
set(INCISE_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
incise_embed_shaders(${INCISE_SHADER_CPP} ${INCISE_SHADER_FILES})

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
