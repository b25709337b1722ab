# Benchmarks: built with the tests, run by hand (see BENCHMARKS.md); never registered with ctest.
add_executable(lao-bench-cpu LAOBenchmark.cxx)
target_compile_definitions(lao-bench-cpu PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(lao-bench-cpu PRIVATE LAOCore LAOIO)

add_executable(lao-bench-multires MultiresBenchmark.cxx)
target_compile_definitions(lao-bench-multires PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(lao-bench-multires PRIVATE LAOCore LAOIO)

add_executable(lao-bench-gl GLBenchmark.cxx)
target_compile_definitions(lao-bench-gl PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(lao-bench-gl PRIVATE LAOCore LAOIO LAOGL)

# Peer baseline against VTK's GPU ray caster; built when VTK (Debian's libvtk9-dev) is there.
find_package(VTK QUIET COMPONENTS RenderingVolumeOpenGL2 RenderingOpenGL2 RenderingCore CommonCore CommonDataModel)
if(VTK_FOUND)
  add_executable(lao-bench-vtk VTKPeerBenchmark.cxx)
  target_compile_definitions(lao-bench-vtk PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
  target_link_libraries(lao-bench-vtk PRIVATE LAOCore LAOIO ${VTK_LIBRARIES})
  vtk_module_autoinit(TARGETS lao-bench-vtk MODULES ${VTK_LIBRARIES})
endif()
