# Thin VTK adapters (vtkImageData, TFs, IJKToRAS) over Core types. Optional: without VTK nothing is defined
# and LAO_HAVE_VTK is OFF, so the rest of the build and its tests do not depend on VTK.
find_package(VTK QUIET COMPONENTS CommonCore CommonDataModel CommonMath RenderingCore)
if(NOT VTK_FOUND)
  lao_part_missing("VTK not found, LAOVTK adapters not built")
  set(LAO_HAVE_VTK OFF CACHE INTERNAL "LAOVTK adapters are built")
  return()
endif()
set(LAO_HAVE_VTK ON CACHE INTERNAL "LAOVTK adapters are built")

add_library(LAOVTK STATIC VTKAdapters.cxx)
target_include_directories(LAOVTK PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# PUBLIC: VTKAdapters.h includes VTK headers.
target_link_libraries(LAOVTK PUBLIC LAOCore VTK::CommonCore VTK::CommonDataModel VTK::CommonMath VTK::RenderingCore)
# Static, but linked into Slicer's shared module libraries in Slicer mode.
set_target_properties(LAOVTK PROPERTIES POSITION_INDEPENDENT_CODE ON)

# LAO inside VTK's GPU ray caster (the mapper 3D Slicer's 3D view uses) and an offscreen view for the CLI,
# the tests and the benchmark. Debian's VTK renders through GLX: X11 is needed to tell "no X server".
find_package(VTK QUIET COMPONENTS RenderingVolumeOpenGL2 RenderingOpenGL2 RenderingVolume IOImage)
find_package(X11)
if(VTK_FOUND AND X11_FOUND)
  include(${CMAKE_CURRENT_SOURCE_DIR}/VTKRendering.cmake)
  lao_embed_vtk_shading(embedded)
  add_library(LAOVTKRendering STATIC ${LAO_VTK_RENDERING_SOURCES} ${embedded})
  target_include_directories(LAOVTKRendering PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(LAOVTKRendering PUBLIC LAOVTK VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2
    VTK::RenderingVolume PRIVATE X11::X11)
  set_target_properties(LAOVTKRendering PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # Registers VTK's OpenGL implementations (vtkGPUVolumeRayCastMapper::New -> the OpenGL2 mapper).
  vtk_module_autoinit(TARGETS LAOVTKRendering MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
else()
  lao_part_missing("VTK's OpenGL volume rendering or X11 not found, the VTK renderer is not built")
endif()
