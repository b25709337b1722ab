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
# libFuzzer targets of the input parsers (scripts/fuzz): clang, ASan + UBSan, only Core, IO and the targets.
option(LAO_FUZZ "Build the libFuzzer targets (clang) instead of the project" OFF)
# The test command turns this on: a part that would be skipped for a missing package fails the configure
# instead, so CI cannot pass without the VTK, Qt and GUI suites.
option(LAO_REQUIRE_ALL "Fail the configure when an optional part (VTK renderer, Qt widgets, viewer) cannot be built" OFF)
function(lao_part_missing text)
  if(LAO_REQUIRE_ALL)
    message(FATAL_ERROR "LAO: ${text} (LAO_REQUIRE_ALL is on; scripts/bootstrap installs what is missing)")
  endif()
  message(STATUS "LAO: ${text}")
endfunction()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(LAO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LAO_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  # Coverage for libFuzzer everywhere, and the sanitizers that turn a bad read into a finding.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  set(LAO_RESOURCES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/Resources)
  # Debian's ITK headers know GCC only: a shim, included first, reads their compiler-feature header as GCC
  # would; ITK's own later include of it is then a no-op.
  add_compile_options(-include ${CMAKE_CURRENT_SOURCE_DIR}/Testing/Fuzz/compat/ITKCompilerDetectionForClang.h)
  add_subdirectory(Logic/LAOCore)
  add_subdirectory(Logic/LAOIO)
  enable_testing()
  add_subdirectory(Testing/Fuzz)
  return()
endif()

# Slicer extension metadata (read by Slicer's extension build: UseSlicer, the description and packaging).
set(EXTENSION_NAME LAO)
set(EXTENSION_HOMEPAGE "https://github.com/lao-project/lao")
set(EXTENSION_CATEGORY "Rendering")
set(EXTENSION_CONTRIBUTORS "LAO developers")
set(EXTENSION_DESCRIPTION "Local ambient occlusion (Hernell, Ljung and Ynnerman, IEEE TVCG 2010) for CT volume \
rendering: soft, gradient-free ambient shadows, an emission transfer function that makes chosen tissue glow, an \
absorption transfer function for faint tissue, and clip planes whose cut faces are lit correctly.")
set(EXTENSION_ICONURL "https://raw.githubusercontent.com/lao-project/lao/main/Resources/Icons/LAO.png")
set(EXTENSION_SCREENSHOTURLS
  "https://raw.githubusercontent.com/lao-project/lao/main/docs/images/viewer-pancreas-vessels.png")
set(EXTENSION_DEPENDS "NA")

# Slicer mode when the Slicer build tree is found (-DSlicer_DIR=...); standalone otherwise
# (docs/ARCHITECTURE.md). Slicer mode is the extension build.
find_package(Slicer QUIET)
if(Slicer_FOUND)
  set(LAO_SLICER_MODE ON)
  include(${Slicer_USE_FILE})
  # The project's static libraries are linked into Slicer's shared module libraries.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  message(STATUS "LAO: building as a 3D Slicer loadable module (Slicer ${Slicer_VERSION} at ${Slicer_DIR})")
else()
  set(LAO_SLICER_MODE OFF)
  message(STATUS "LAO: building standalone (3D Slicer not found)")
endif()

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # Slicer's own headers warn under -Wpedantic (10-25 times a file): standalone only.
  add_compile_options(-Wall -Wextra -Wno-unused-parameter)
  if(NOT LAO_SLICER_MODE)
    add_compile_options(-Wpedantic)
  endif()
  if(LAO_SANITIZE STREQUAL "thread")
    add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
    add_link_options(-fsanitize=thread)
  elseif(LAO_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()

set(LAO_RESOURCES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/Resources)

add_subdirectory(Logic)
add_subdirectory(MRML)
# The Qt widgets serve the viewer and the module panel; a Slicer library subset without its Qt tier has no
# module to host them.
if(NOT LAO_SLICER_MODE OR NOT Slicer_SUBSET OR Slicer_SUBSET_QT)
  add_subdirectory(Widgets)
endif()
add_subdirectory(LAOModule)
if(NOT LAO_SLICER_MODE)
  add_subdirectory(Applications)
endif()

if(LAO_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif()

# Extension packaging: needs a full Slicer build tree (the library subset has no packaging).
if(LAO_SLICER_MODE)
  if(DEFINED Slicer_EXTENSION_GENERATE_CONFIG AND DEFINED Slicer_EXTENSION_CPACK)
    include(${Slicer_EXTENSION_GENERATE_CONFIG})
    include(${Slicer_EXTENSION_CPACK})
  else()
    message(STATUS "LAO: this Slicer build tree has no extension packaging (Slicer_EXTENSION_CPACK): not packaged")
  endif()
endif()
