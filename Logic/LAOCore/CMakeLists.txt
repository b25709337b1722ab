# Plain C++17 + GLM: no VTK, ITK or Qt here (docs/ARCHITECTURE.md, "Layers").
find_package(glm REQUIRED)
find_package(Threads REQUIRED)

add_library(LAOCore STATIC
  AdaptiveSampling.cxx
  AttributeMap.cxx
  BlockPyramid.cxx
  Camera.cxx
  Classification.cxx
  DisplayVolume.cxx
  Halo.cxx
  ImageMetrics.cxx
  LAOError.cxx
  LAOParameters.cxx
  ParameterTable.cxx
  Settings.cxx
  LAOReference.cxx
  LAOReferenceRelight.cxx
  LAOReferenceRows.cxx
  LAOSetup.cxx
  LargeBuffer.cxx
  LightRegion.cxx
  LODSelection.cxx
  PackedLAO.cxx
  PackedLAORelight.cxx
  PackedLAOPlan.cxx
  PackedVolume.cxx
  Phantom.cxx
  RayDirections.cxx
  Renderer.cxx
  TransferFunction.cxx
  Volume.cxx
  VolumeProperty.cxx
)
target_include_directories(LAOCore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(LAOCore PUBLIC glm::glm Threads::Threads)
# Static, but linked into Slicer's shared module libraries in Slicer mode.
set_target_properties(LAOCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The row kernel's auto-vectorised loops (emission per channel, the per-ray sums) select on comparisons;
# GCC vectorises them only when it may assume no floating-point traps (we never enable them); the flag
# itself changes no rounding.
set_source_files_properties(LAOReferenceRows.cxx PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
