# The workstation window (app/viewer). GL-free parts run as ordinary tests; the window
# tests start `incise view` under Xvfb (the whole executable runs inside `xvfb-run -a`).
add_executable(incise_viewer_tests viewer_unit_test.cpp viewer_render_test.cpp viewer_window_test.cpp)
target_link_libraries(incise_viewer_tests PRIVATE incise_viewer incise_test_support GTest::gtest_main incise_warnings)
target_compile_definitions(incise_viewer_tests PRIVATE INCISE_EXE="$<TARGET_FILE:incise>")
add_dependencies(incise_viewer_tests incise)

gtest_discover_tests(incise_viewer_tests TEST_FILTER "ViewerUnit*" TEST_PREFIX "viewer.unit." DISCOVERY_TIMEOUT 60)
# What the viewer needs of the ray caster (bands, prepare), headless on OSMesa.
gtest_discover_tests(incise_viewer_tests TEST_FILTER "ViewerRender*" TEST_PREFIX "viewer.render." DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS gl)

find_program(XVFB_RUN xvfb-run)
set(_window_tests ScenarioCutRotateImpregnationUndoSave KilledMidCutRestoresTheCut PickReportsTheSegmentAtKnownPixels
  BadInputIsReportedWithoutCrashing ShapeIsPlacedByASliceClickAndTechniqueSwitchesUndo
  InputIsHandledWhileAFullQualityFrameRefines ADragPreviewsTheSimplifiedClipAndFullQualityIsExact)
foreach(t ${_window_tests})
  if(XVFB_RUN)
    add_test(NAME viewer.window.${t}
             COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:incise_viewer_tests>
                     --gtest_filter=ViewerWindow.${t})
    set_tests_properties(viewer.window.${t} PROPERTIES TIMEOUT 600 LABELS "viewer;window")
  else()
    add_test(NAME viewer.window.${t}
             COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED viewer.window.${t}: xvfb-run is not installed (Debian package xvfb)")
    set_tests_properties(viewer.window.${t} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED" LABELS "viewer;window")
  endif()
endforeach()
