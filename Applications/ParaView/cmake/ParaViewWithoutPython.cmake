# Debian's ParaView CMake package declares the Python modules and pvpython of python3-paraview, and stops
# when they are not installed. python3-paraview conflicts with python3-vtk9, which Debian's libvtk9-dev (the
# main build's VTK) needs, so they are absent here. The plugin and its tests use no Python: this makes a copy
# of the package's CMake files in the build tree with Python off (PARAVIEW_USE_PYTHON, VTK_WRAP_PYTHON) and
# every path still pointing at the installed ParaView, and points ParaView_DIR at it. Nothing installed is
# touched; with python3-paraview installed the original package is used as it is.
find_path(LAO_PARAVIEW_INSTALLED_DIR paraview-config.cmake
  PATH_SUFFIXES cmake/paraview-5.11 PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib)
if(NOT LAO_PARAVIEW_INSTALLED_DIR OR EXISTS /usr/bin/pvpython)
  return()
endif()
# The wrapping hierarchy files of ParaView's VTK ship only in python3-paraview: scripts/bootstrap-paraview
# unpacks them from that package (not installed) and prints the folder.
set(LAO_PARAVIEW_HIERARCHY_DIR "" CACHE PATH "ParaView's vtk/hierarchy/ParaView folder (scripts/bootstrap-paraview)")
if(NOT IS_DIRECTORY "${LAO_PARAVIEW_HIERARCHY_DIR}")
  message(FATAL_ERROR "LAO ParaView: LAO_PARAVIEW_HIERARCHY_DIR '${LAO_PARAVIEW_HIERARCHY_DIR}' is not a folder; "
    "expected the one scripts/bootstrap-paraview prints (ParaView's wrapping hierarchy files)")
endif()
set(orig ${LAO_PARAVIEW_INSTALLED_DIR})
set(copy ${CMAKE_BINARY_DIR}/paraview-cmake-without-python)
file(GLOB_RECURSE files RELATIVE ${orig} ${orig}/*.cmake ${orig}/*.in ${orig}/*.xsl ${orig}/*.cxx ${orig}/*.h)
foreach(f IN LISTS files)
  get_filename_component(dir ${orig}/${f} DIRECTORY)
  file(READ ${orig}/${f} text)
  # Install prefixes computed from where the file lies: from the installed file's place instead.
  string(REPLACE "\"\${CMAKE_CURRENT_LIST_FILE}\" PATH)" "\"${orig}/${f}\" PATH)" text "${text}")
  string(REPLACE "set(_vtk_module_import_prefix \"\${CMAKE_CURRENT_LIST_DIR}\")"
    "set(_vtk_module_import_prefix \"${dir}\")" text "${text}")
  string(REPLACE "\${CMAKE_CURRENT_LIST_DIR}/.." "${dir}/.." text "${text}")
  string(REPLACE "set(\"\${CMAKE_FIND_PACKAGE_NAME}_WRAP_PYTHON\" \"ON\")"
    "set(\"\${CMAKE_FIND_PACKAGE_NAME}_WRAP_PYTHON\" \"OFF\")" text "${text}")
  string(REPLACE "\${_vtk_module_import_prefix}/lib/${CMAKE_LIBRARY_ARCHITECTURE}/vtk/hierarchy/ParaView"
    "${LAO_PARAVIEW_HIERARCHY_DIR}" text "${text}")
  string(REPLACE "set(PARAVIEW_USE_PYTHON \"ON\")" "set(PARAVIEW_USE_PYTHON \"OFF\")" text "${text}")
  # The tools' export lists pvpython, which python3-paraview installs.
  string(REPLACE "if(NOT EXISTS \"\${_cmake_file}\")"
    "if(NOT EXISTS \"\${_cmake_file}\" AND NOT _cmake_file MATCHES \"/pvpython$\")" text "${text}")
  set(out ${copy}/${f})
  set(old "-")
  if(EXISTS ${out})
    file(READ ${out} old)
  endif()
  if(NOT EXISTS ${out} OR NOT old STREQUAL text)
    file(WRITE ${out} "${text}")
  endif()
endforeach()
set(ParaView_DIR ${copy} CACHE PATH "ParaView's CMake package (a copy without Python)" FORCE)
message(STATUS "LAO ParaView: python3-paraview is not installed (it conflicts with libvtk9-dev); using "
  "ParaView's CMake package without Python from ${copy}")
