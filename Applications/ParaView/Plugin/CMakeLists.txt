# The LAO Volume representation draws with LAOParaViewRendering, which needs X11 (Rendering/CMakeLists.txt).
find_package(X11)
set(modules LAOParaViewFilters)
set(module_files ${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module)
if(X11_FOUND)
  list(APPEND modules LAOParaViewRepresentations)
  list(APPEND module_files ${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module)
else()
  message(STATUS "LAO ParaView: X11 not found, the plugin has no LAO Volume representation")
endif()
paraview_add_plugin(LAOParaView
  REQUIRED_ON_SERVER
  VERSION "1.0"
  MODULES ${modules}
  MODULE_FILES ${module_files})
# The XML is generated (Filters/CMakeLists.txt); ParaView's help pages are made from it.
add_dependencies(LAOParaView_doc LAOParaViewProperties)
