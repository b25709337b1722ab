# The LAO shading inside VTK's GPU ray caster (Logic/LAOVTK: LAOPresentation, LAOVolume), compiled again
# against ParaView's VTK for the plugin's rendering tests; the standalone build compiles the same sources
# against Debian's VTK 9.1. Not part of the plugin itself.
find_package(X11)
if(NOT X11_FOUND)
  message(STATUS "LAO ParaView: X11 not found, the LAO rendering library and its tests are not built")
  return()
endif()
set(src ${LAO_ROOT}/Logic/LAOVTK)
set(vtk_shaders ${LAO_RESOURCES_DIR}/Shaders/vtk_lao_shading_dec.glsl
  ${LAO_RESOURCES_DIR}/Shaders/vtk_lao_shading_impl.glsl)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/VTKEmbeddedFiles.cxx)
string(REPLACE ";" "|" shader_list "${vtk_shaders}")
add_custom_command(OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded} "-DFILES=${shader_list}" -DNAMESPACE=lao::vtk
    -DHEADER=LAOVTK/VTKEmbeddedFiles.h -P ${LAO_ROOT}/cmake/EmbedFiles.cmake
  DEPENDS ${vtk_shaders} ${LAO_ROOT}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the VTK shading"
  VERBATIM)
add_library(LAOParaViewRendering STATIC ${src}/LAOPresentation.cxx ${src}/LAOVolumeRendering.cxx
  ${src}/DisplayCheck.cxx ${embedded})
target_include_directories(LAOParaViewRendering PUBLIC ${LAO_ROOT}/Logic)
# VTKAdapters.cxx is already compiled into the static filter module: linked from there, not twice (two
# archives defining the same symbols).
target_link_libraries(LAOParaViewRendering PUBLIC LAOCore LAOParaViewFilters VTK::CommonCore
  VTK::CommonDataModel VTK::CommonMath VTK::RenderingCore VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2
  VTK::RenderingVolume PRIVATE X11::X11)
# Registers VTK's OpenGL implementations (vtkGPUVolumeRayCastMapper::New -> the OpenGL2 mapper).
vtk_module_autoinit(TARGETS LAOParaViewRendering MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
