# lao-viewer through its public slots (label gui), under xvfb-run when it is there.
if(TARGET LAOViewer)
  add_executable(LAOViewerTests ViewerTests.cxx)
  target_include_directories(LAOViewerTests PRIVATE ${PROJECT_SOURCE_DIR}/Testing/Cxx)
  target_compile_definitions(LAOViewerTests PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
  target_link_libraries(LAOViewerTests PRIVATE LAOViewer GTest::gtest)
  lao_add_x_tests(LAOViewerTests "GUI." gui)
endif()
