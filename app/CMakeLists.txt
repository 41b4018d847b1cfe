# app: the `incise` command line. incise_cli holds everything but main() so tests can
# drive the scene file and the commands.
add_library(incise_cli
  cli.cpp
  framing.cpp
  clip_options.cpp
  image_output.cpp
  views.cpp
  legend.cpp
  text/glyph_raster.cpp
  scene_file.cpp
  scene_data.cpp
  render_backend.cpp
  cmd_render.cpp
  cmd_phantom.cpp
  cmd_info.cpp
  cmd_mesh.cpp
  cmd_sdf.cpp
  cmd_features.cpp
)
target_link_libraries(incise_cli PUBLIC incise_render_gl incise_render_core incise_segmentation incise_io
  PRIVATE incise_warnings nlohmann_json::nlohmann_json)
target_link_libraries(incise_cli PUBLIC CLI11::CLI11 PRIVATE Freetype::Freetype)

if(INCISE_WITH_GLFW)
  add_subdirectory(viewer)
endif()

add_executable(incise main.cpp)
target_link_libraries(incise PRIVATE incise_cli incise_warnings)
if(INCISE_WITH_GLFW)
  target_link_libraries(incise PRIVATE incise_viewer)
  target_compile_definitions(incise PRIVATE INCISE_WITH_VIEWER)
endif()
add_subdirectory(study)  # incise study (app/study/), linked into incise
