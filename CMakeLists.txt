cmake_minimum_required(VERSION 3.16)
# C is needed by VTK's and ITK's MPI/HDF5 lookups.
project(LAO VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# OFF; ON or address: AddressSanitizer + UndefinedBehaviorSanitizer; thread: ThreadSanitizer (the
# pipeline's threading tests).
set(LAO_SANITIZE OFF CACHE STRING "Sanitizers: OFF, ON (= address), address or thread")
option(LAO_BUILD_TESTING "Build the GoogleTest suites and benchmarks" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)
  if(LAO_SANITIZE STREQUAL "thread")
    add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
    add_link_options(-fsanitize=thread)
  elseif(LAO_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()

# Slicer mode when the Slicer build tree is found; standalone otherwise (DESIGN.md).
find_package(Slicer QUIET)
if(Slicer_FOUND)
  set(LAO_SLICER_MODE ON)
  include(${Slicer_USE_FILE})
  message(STATUS "LAO: building as a 3D Slicer loadable module")
else()
  set(LAO_SLICER_MODE OFF)
  message(STATUS "LAO: building standalone (3D Slicer not found)")
endif()

set(LAO_RESOURCES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/Resources)

add_subdirectory(Logic)
add_subdirectory(MRML)
add_subdirectory(Widgets)
add_subdirectory(LAOModule)
if(NOT LAO_SLICER_MODE)
  add_subdirectory(Applications)
endif()

if(LAO_BUILD_TESTING AND NOT LAO_SLICER_MODE)
  enable_testing()
  add_subdirectory(Testing)
endif()
