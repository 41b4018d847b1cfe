# app/viewer: `incise view`, the workstation window (GLFW + our own GL + FreeType text).
find_package(Freetype REQUIRED)
add_library(incise_viewer
  view_command.cpp
  viewer_app.cpp
  document.cpp
  events.cpp
  picking.cpp
  slice_view.cpp
  view_math.cpp
  refine.cpp
  preview_clip.cpp
  glyph_atlas.cpp
  canvas.cpp
  window.cpp
)
target_link_libraries(incise_viewer PUBLIC incise_cli
  PRIVATE incise_warnings nlohmann_json::nlohmann_json Freetype::Freetype PkgConfig::GLFW3 Threads::Threads)
