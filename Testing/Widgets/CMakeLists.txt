# LAOWidgets tests (label gui): Qt + VTK widgets need an X server, so the executable runs under xvfb-run when
# it is found (as LAOVTKRenderTests); without a display every test skips saying so.
if(NOT TARGET LAOWidgets)
  return()
endif()
find_package(Qt5 QUIET COMPONENTS Test)
find_package(X11)
if(NOT Qt5Test_FOUND OR NOT X11_FOUND)
  lao_part_missing("Qt5Test or X11 not found, LAOWidgetsTests not built")
  return()
endif()

add_executable(LAOWidgetsTests
  WidgetsTestMain.cxx
  TransferFunctionEditorTests.cxx
  LAOPanelTests.cxx
  PanelTableTests.cxx
)
target_compile_definitions(LAOWidgetsTests PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(LAOWidgetsTests PRIVATE LAOWidgets LAOIO Qt5::Test X11::X11 GTest::gtest)
lao_add_x_tests(LAOWidgetsTests "Widgets." gui)

# Not a test: shows the panel with the ct-bone preset and a synthetic histogram and writes it to a PNG.
#   xvfb-run -a -s "-screen 0 1280x1024x24" build/Testing/Widgets/lao-panel-screenshot panel.png
add_executable(lao-panel-screenshot panel-screenshot.cxx)
target_link_libraries(lao-panel-screenshot PRIVATE LAOWidgets LAOIO)
