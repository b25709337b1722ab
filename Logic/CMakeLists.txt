add_subdirectory(Core)
add_subdirectory(IO)
add_subdirectory(GL)
add_subdirectory(Pipeline)
add_subdirectory(VTK)

# Slicer-mode facade (vtkSlicerModuleLogic) over lao::Pipeline; standalone builds use the pipeline directly.
if(LAO_SLICER_MODE)
  SlicerMacroBuildModuleLogic(
    NAME vtkSlicerLAOModuleLogic
    EXPORT_DIRECTIVE "VTK_SLICER_LAO_MODULE_LOGIC_EXPORT"
    # MRML/ is configured after Logic/, so its folders are not yet in Slicer_ModuleMRML_INCLUDE_DIRS.
    INCLUDE_DIRECTORIES
      ${PROJECT_SOURCE_DIR}/MRML
      ${PROJECT_BINARY_DIR}/MRML
      ${CMAKE_CURRENT_SOURCE_DIR}/Core
    SRCS
      vtkSlicerLAOLogic.cxx
      vtkSlicerLAOLogic.h
    TARGET_LIBRARIES
      vtkSlicerLAOModuleMRML
      vtkSlicerVolumeRenderingModuleMRML
      vtkSlicerVolumeRenderingModuleLogic
      LAOPipeline
      LAOIO
      LAOVTK
      LAOVTKRendering
    )
endif()
