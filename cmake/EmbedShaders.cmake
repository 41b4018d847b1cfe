# incise_embed_shaders(OUT_CPP BASE_DIR FILES...) turns .glsl files into a C++ table
# (name -> source) so shaders live in .glsl files with real line numbers. A file's name
# is its path below BASE_DIR ("ray/raycast.frag", "common/optical_model.glsl").
function(incise_embed_shaders out_cpp base_dir)
  set(script "${CMAKE_CURRENT_BINARY_DIR}/embed_shaders.cmake")
  file(WRITE "${script}" [=[
string(REPLACE "|" ";" FILES "${FILES}")
set(content "// Generated from .glsl files; do not edit.\n#include \"render/gl/shader_sources.h\"\nnamespace incise::gl {\nconst std::vector<ShaderSource>& embeddedShaders() {\n  static const std::vector<ShaderSource> table = {\n")
foreach(f IN LISTS FILES)
  file(RELATIVE_PATH name "${BASE}" "${f}")
  file(READ "${f}" src)
  string(APPEND content "    {\"${name}\", R\"__glsl__(${src})__glsl__\"},\n")
endforeach()
string(APPEND content "  };\n  return table;\n}\n}  // namespace incise::gl\n")
file(WRITE "${OUT}.tmp" "${content}")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUT}.tmp" "${OUT}")
]=])
  # The file list travels as one argument joined by '|' (a ';' would split the shell command).
  string(REPLACE ";" "|" files_arg "${ARGN}")
  add_custom_command(OUTPUT "${out_cpp}"
    COMMAND ${CMAKE_COMMAND} "-DFILES=${files_arg}" "-DOUT=${out_cpp}" "-DBASE=${base_dir}" -P "${script}"
    DEPENDS ${ARGN} "${script}"
    COMMENT "Embedding shaders"
    VERBATIM)
endfunction()
