# LAOWidgets: Qt + VTK widgets (transfer-function editors, LAO controls, the parameters model) shared by the
# standalone viewer and the Slicer module panel. No Slicer dependency. Built when Qt5 Widgets, VTK's Qt
# widget and its chart modules are found (Debian: qtbase5-dev, libvtk9-qt-dev).
find_package(Qt5 QUIET COMPONENTS Widgets)
find_package(VTK QUIET COMPONENTS GUISupportQt ChartsCore ViewsContext2D RenderingContextOpenGL2
  RenderingOpenGL2 RenderingFreeType InteractionStyle)
if(NOT Qt5Widgets_FOUND OR NOT VTK_FOUND OR NOT TARGET LAOVTK)
  lao_part_missing("Qt5 Widgets, VTK's GUISupportQt/ChartsCore or LAOVTK not found, LAOWidgets not built")
  return()
endif()

# Headers included as "LAOWidgets/LAOPanel.h" (the library's name: no generic name on Slicer's include path).
add_library(LAOWidgets STATIC
  LAOWidgets/LAOPanel.cxx
  LAOWidgets/LAOPanelSections.cxx
  LAOWidgets/ParametersModel.cxx
  LAOWidgets/TransferFunctionEditor.cxx
  LAOWidgets/TransferFunctionView.cxx
)
target_include_directories(LAOWidgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# PUBLIC: TransferFunctionView.h derives from QVTKOpenGLNativeWidget.
target_link_libraries(LAOWidgets PUBLIC LAOVTK LAOPipeline Qt5::Widgets VTK::GUISupportQt VTK::ChartsCore
  VTK::ViewsContext2D VTK::RenderingContextOpenGL2 VTK::RenderingOpenGL2 VTK::RenderingFreeType
  VTK::InteractionStyle)
# Static, but linked into Slicer's shared module libraries in Slicer mode.
set_target_properties(LAOWidgets PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
# Registers VTK's OpenGL implementations: the context-2D device of the charts, the OpenGL render window
# and text rendering for the axis labels.
vtk_module_autoinit(TARGETS LAOWidgets MODULES VTK::RenderingContextOpenGL2 VTK::RenderingOpenGL2
  VTK::RenderingFreeType VTK::InteractionStyle)
