# Benchmarks: built with the tests, run by hand (see BENCHMARKS.md); never registered with ctest.
add_executable(lao-bench-cpu LAOBenchmark.cxx)
target_compile_definitions(lao-bench-cpu PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(lao-bench-cpu PRIVATE LAOCore LAOIO)

add_executable(lao-bench-multires MultiresBenchmark.cxx)
target_compile_definitions(lao-bench-multires PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(lao-bench-multires PRIVATE LAOCore LAOIO)

add_executable(lao-bench-pipeline PipelineBenchmark.cxx)
target_compile_definitions(lao-bench-pipeline PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(lao-bench-pipeline PRIVATE LAOPipeline LAOIO)

add_executable(lao-bench-gl GLBenchmark.cxx)
target_compile_definitions(lao-bench-gl PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(lao-bench-gl PRIVATE LAOCore LAOIO LAOGL)

# LAO in VTK's GPU ray caster against VTK's own modes; built with the VTK renderer (Logic/LAOVTK).
if(TARGET LAOVTKRendering)
  add_executable(lao-bench-vtk VTKPeerBenchmark.cxx)
  target_compile_definitions(lao-bench-vtk PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
  target_link_libraries(lao-bench-vtk PRIVATE LAOVTKRendering LAOPipeline LAOIO)
endif()

# The viewer's own pipeline: open to first LAO frame, UI latency during LAO, frames per second.
if(TARGET LAOViewer)
  add_executable(lao-bench-viewer ViewerBenchmark.cxx)
  target_compile_definitions(lao-bench-viewer PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
  target_link_libraries(lao-bench-viewer PRIVATE LAOViewer)
endif()

add_executable(lao-bench-relight RelightBenchmark.cxx)
target_compile_definitions(lao-bench-relight PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(lao-bench-relight PRIVATE LAOPipeline LAOIO)
