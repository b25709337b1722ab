# The LAO shading inside VTK's GPU ray caster (Logic/LAOVTK: LAOPresentation, LAOVolume), compiled again
# against ParaView's VTK for the plugin's rendering tests; the standalone build compiles the same sources
# against Debian's VTK 9.1. Not part of the plugin itself.
find_package(X11)
if(NOT X11_FOUND)
  message(STATUS "LAO ParaView: X11 not found, the LAO rendering library and its tests are not built")
  return()
endif()
include(${LAO_ROOT}/Logic/LAOVTK/VTKRendering.cmake)
lao_embed_vtk_shading(embedded)
add_library(LAOParaViewRendering STATIC ${LAO_VTK_RENDERING_SOURCES} ${embedded})
target_include_directories(LAOParaViewRendering PUBLIC ${LAO_ROOT}/Logic)
# VTKAdapters.cxx is already compiled into the static filter module: linked from there, not twice (two
# archives defining the same symbols).
target_link_libraries(LAOParaViewRendering PUBLIC LAOCore LAOParaViewFilters VTK::CommonCore
  VTK::CommonDataModel VTK::CommonMath VTK::RenderingCore VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2
  VTK::RenderingVolume PRIVATE X11::X11)
# Registers VTK's OpenGL implementations (vtkGPUVolumeRayCastMapper::New -> the OpenGL2 mapper).
vtk_module_autoinit(TARGETS LAOParaViewRendering MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
