# Slicer-mode tests (label slicer): the MRML node and the logic against 3D Slicer's own MRML libraries.
# Every test fails on any VTK error or warning output it does not expect (vtkTestingOutputWindow, as
# Slicer's tests do with WITH_VTK_ERROR_OUTPUT_CHECK).
add_executable(LAOSlicerTests
  SlicerNodeTests.cxx
  SlicerLogicTests.cxx
  SlicerRenderTests.cxx
  SlicerTestMain.cxx
)
target_include_directories(LAOSlicerTests PRIVATE
  ${MRMLCore_INCLUDE_DIRS} ${MRMLLogic_INCLUDE_DIRS} ${MRMLDisplayableManager_INCLUDE_DIRS} ${vtkAddon_INCLUDE_DIRS}
  ${Slicer_Base_INCLUDE_DIRS}
  ${Slicer_ModuleMRML_INCLUDE_DIRS} ${Slicer_ModuleLogic_INCLUDE_DIRS}
  ${PROJECT_SOURCE_DIR}/MRML ${PROJECT_BINARY_DIR}/MRML ${PROJECT_SOURCE_DIR}/Logic ${PROJECT_BINARY_DIR}/Logic)
target_link_libraries(LAOSlicerTests PRIVATE vtkSlicerLAOModuleLogic vtkSlicerLAOModuleMRML
  vtkSlicerVolumeRenderingModuleLogic vtkSlicerVolumeRenderingModuleMRMLDisplayableManager LAOIO GTest::gtest)
target_compile_definitions(LAOSlicerTests PRIVATE LAO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
lao_add_x_tests(LAOSlicerTests "Slicer." slicer)

# The loadable module (LAOModule/) as Slicer loads it: only where Slicer's Qt libraries are (a full Slicer
# build, or the Slicer library subset's qt stage).
if(TARGET qSlicerLAOModule)
  find_package(Qt5 REQUIRED COMPONENTS Test)
  add_executable(LAOSlicerModuleTests ModuleTests.cxx ModuleTestMain.cxx)
  target_include_directories(LAOSlicerModuleTests PRIVATE
    ${MRMLCore_INCLUDE_DIRS} ${MRMLLogic_INCLUDE_DIRS} ${MRMLDisplayableManager_INCLUDE_DIRS}
    ${vtkAddon_INCLUDE_DIRS} ${Slicer_Base_INCLUDE_DIRS} ${qMRMLWidgets_INCLUDE_DIRS}
    ${Slicer_ModuleMRML_INCLUDE_DIRS} ${Slicer_ModuleLogic_INCLUDE_DIRS}
    ${PROJECT_SOURCE_DIR}/MRML ${PROJECT_BINARY_DIR}/MRML ${PROJECT_SOURCE_DIR}/Logic ${PROJECT_BINARY_DIR}/Logic
    ${PROJECT_SOURCE_DIR}/LAOModule ${PROJECT_BINARY_DIR}/LAOModule)
  target_link_libraries(LAOSlicerModuleTests PRIVATE qSlicerLAOModule vtkSlicerVolumeRenderingModuleLogic
    vtkSlicerVolumeRenderingModuleMRMLDisplayableManager Qt5::Test GTest::gtest)
  target_compile_definitions(LAOSlicerModuleTests PRIVATE LAO_MODULE_PLUGIN="$<TARGET_FILE:qSlicerLAOModule>"
    LAO_VOLUME_RENDERING_SHARE_DIR="${Slicer_HOME}/${Slicer_QTLOADABLEMODULES_SHARE_DIR}/VolumeRendering")
  lao_add_x_tests(LAOSlicerModuleTests "Module." slicer)
endif()

# Benchmark (not a test): Slicer's main thread while the logic's worker computes (BENCHMARKS.md).
add_executable(lao-bench-slicer ${PROJECT_SOURCE_DIR}/Testing/Performance/SlicerBenchmark.cxx)
target_include_directories(lao-bench-slicer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${MRMLCore_INCLUDE_DIRS} ${MRMLLogic_INCLUDE_DIRS} ${MRMLDisplayableManager_INCLUDE_DIRS} ${vtkAddon_INCLUDE_DIRS}
  ${Slicer_Base_INCLUDE_DIRS} ${Slicer_ModuleMRML_INCLUDE_DIRS} ${Slicer_ModuleLogic_INCLUDE_DIRS}
  ${PROJECT_SOURCE_DIR}/MRML ${PROJECT_BINARY_DIR}/MRML ${PROJECT_SOURCE_DIR}/Logic ${PROJECT_BINARY_DIR}/Logic)
target_link_libraries(lao-bench-slicer PRIVATE vtkSlicerLAOModuleLogic vtkSlicerLAOModuleMRML
  vtkSlicerVolumeRenderingModuleLogic vtkSlicerVolumeRenderingModuleMRMLDisplayableManager LAOIO GTest::gtest)
target_compile_definitions(lao-bench-slicer PRIVATE LAO_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
