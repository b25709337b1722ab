# lao-viewer: Qt5 main window with the LAO 3D view (Logic/LAOVTK) and progressive LAO (Logic/LAOPipeline).
find_package(Qt5 QUIET COMPONENTS Widgets)
find_package(VTK QUIET COMPONENTS GUISupportQt InteractionStyle InteractionWidgets)
if(NOT Qt5_FOUND OR NOT VTK_FOUND OR NOT TARGET LAOVTKRendering OR NOT TARGET LAOWidgets)
  lao_part_missing("Qt5, VTK's Qt support or the VTK renderer missing: lao-viewer is not built")
  return()
endif()
set(CMAKE_AUTOMOC ON)
# The window as a library too: the viewer tests drive its public slots.
add_library(LAOViewer STATIC ViewerWindow.cxx)
target_include_directories(LAOViewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(LAOViewer PUBLIC LAOWidgets LAOVTKRendering LAOPipeline LAOIO Qt5::Widgets VTK::GUISupportQt
  VTK::InteractionStyle VTK::InteractionWidgets)
add_executable(lao-viewer main.cxx)
target_link_libraries(lao-viewer PRIVATE LAOViewer LAOCliOptions)
vtk_module_autoinit(TARGETS LAOViewer lao-viewer MODULES VTK::GUISupportQt VTK::InteractionStyle
  VTK::InteractionWidgets VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
install(TARGETS lao-viewer RUNTIME DESTINATION bin)
