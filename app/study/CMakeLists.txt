# incise study (issue 16): the accuracy-versus-time sweep, its plots (PLplot) and reports.
add_library(incise_study study.cpp metrics.cpp outputs.cpp plot.cpp cmd_study.cpp)
target_link_libraries(incise_study PUBLIC incise_cli incise_render_gl incise_render_core incise_io
  PRIVATE incise_warnings PkgConfig::PLPLOT)
target_link_libraries(incise PRIVATE incise_study)
