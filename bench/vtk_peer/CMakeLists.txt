# The VTK peer of the Table 1 benchmark: the same scenes rendered by VTK's volume mappers.
# Built only where VTK's rendering modules are present; links nothing of ours that uses GL
# and is never linked into the product. Debian's VTK renders only through X: run it under
# xvfb-run (scripts/bench-vs-vtk.sh does).
# The rendering modules' link interfaces name these; the product's own VTK lookup
# (cmake/Dependencies.cmake, no rendering modules) does not find them.
find_package(X11 QUIET)
find_package(GLEW QUIET)
find_package(OpenGL QUIET)
foreach(t X11::X11 GLEW::GLEW OpenGL::GL OpenGL::GLX OpenGL::OpenGL)
  if(TARGET ${t})
    set_target_properties(${t} PROPERTIES IMPORTED_GLOBAL TRUE)  # VTK's imported targets name them
  endif()
endforeach()
find_package(VTK 9.1 QUIET OPTIONAL_COMPONENTS RenderingCore RenderingOpenGL2 RenderingVolume
  RenderingVolumeOpenGL2 CommonColor)
if(TARGET VTK::RenderingVolumeOpenGL2 AND TARGET VTK::RenderingOpenGL2 AND TARGET X11::X11 AND TARGET GLEW::GLEW)
  add_executable(incise_vtk_peer vtk_peer.cpp)
  target_link_libraries(incise_vtk_peer PRIVATE incise_bench_scenes VTK::RenderingCore VTK::RenderingOpenGL2
    VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::IOImage incise_warnings)
  vtk_module_autoinit(TARGETS incise_vtk_peer MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
  message(STATUS "bench: VTK rendering modules found, building incise_vtk_peer")
else()
  message(STATUS "bench: VTK rendering modules not found, incise_vtk_peer not built")
endif()
