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
