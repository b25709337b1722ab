# The LAO ParaView plugin: its own build tree against Debian's ParaView 5.11, which brings its own VTK (the
# standalone and Slicer builds use Debian's VTK 9.1 and never see this folder). The engine (Logic/LAOCore)
# has no VTK, so it is compiled here again; the VTK adapters are compiled against ParaView's VTK.
#   cmake -S Applications/ParaView -B build-paraview -G Ninja [-DLAO_CLI=build/Applications/lao/lao]
cmake_minimum_required(VERSION 3.16)
project(LAOParaView C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON) # the engine is linked into the plugin's shared library

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/ParaViewWithoutPython.cmake)
find_package(ParaView 5.11 REQUIRED)
if(NOT PARAVIEW_USE_MPI)
  message(FATAL_ERROR "LAO ParaView: this ParaView is built without MPI; the distributed tests need it")
endif()

set(LAO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(LAO_RESOURCES_DIR ${LAO_ROOT}/Resources)
add_subdirectory(${LAO_ROOT}/Logic/LAOCore ${CMAKE_CURRENT_BINARY_DIR}/LAOCore)

# Presets (the main TF by name): the JSON and 3D Slicer XML readers, without the ITK file IO.
find_package(nlohmann_json 3 REQUIRED)
find_package(pugixml REQUIRED)
add_library(LAOPresets STATIC ${LAO_ROOT}/Logic/LAOIO/Presets.cxx)
target_include_directories(LAOPresets PUBLIC ${LAO_ROOT}/Logic)
target_link_libraries(LAOPresets PUBLIC LAOCore PRIVATE nlohmann_json::nlohmann_json pugixml::pugixml)
target_compile_definitions(LAOPresets PRIVATE LAO_SOURCE_PRESETS_DIR="${LAO_RESOURCES_DIR}/Presets")

add_executable(lao-paraview-properties ParameterProperties.cxx)
target_link_libraries(lao-paraview-properties PRIVATE LAOCore)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(BUILD_SHARED_LIBS ON)

paraview_plugin_scan(
  PLUGIN_FILES ${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin
  PROVIDES_PLUGINS plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  PLUGINS ${plugins}
  AUTOLOAD LAOParaView
  LIBRARY_SUBDIRECTORY paraview-plugins)

add_subdirectory(Rendering) # the LAO shading against ParaView's VTK, for the tests
enable_testing()
add_subdirectory(Testing)
