paraview_add_plugin(LAOParaView
  REQUIRED_ON_SERVER
  VERSION "1.0"
  MODULES LAOParaViewFilters
  MODULE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module)
# The XML is generated (Filters/CMakeLists.txt); ParaView's help pages are made from it.
add_dependencies(LAOParaView_doc LAOParaViewProperties)
