find_package(GTest REQUIRED)
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/cmake/LAOXTests.cmake)
# Slicer mode builds the tests of the Slicer layer (label slicer); the engine's own suites run in the
# standalone build of the same sources.
if(LAO_SLICER_MODE)
  add_subdirectory(Slicer)
  return()
endif()
add_subdirectory(Cxx)
add_subdirectory(Cli)
add_subdirectory(Performance)
add_subdirectory(Viewer)
add_subdirectory(Widgets)
