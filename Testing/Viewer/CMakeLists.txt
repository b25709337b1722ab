# lao-viewer through its public slots (label gui), under xvfb-run when it is there.
if(TARGET LAOViewer)
  add_executable(LAOViewerTests ViewerTests.cxx)
  target_include_directories(LAOViewerTests PRIVATE ${CMAKE_SOURCE_DIR}/Testing/Cxx)
  target_compile_definitions(LAOViewerTests PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
  target_link_libraries(LAOViewerTests PRIVATE LAOViewer GTest::gtest)
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    set_target_properties(LAOViewerTests PROPERTIES
      CROSSCOMPILING_EMULATOR "${XVFB_RUN};-a;-s;-screen 0 1280x1024x24 -noreset")
  endif()
  gtest_discover_tests(LAOViewerTests TEST_PREFIX "GUI." PROPERTIES LABELS gui DISCOVERY_TIMEOUT 120)
endif()
