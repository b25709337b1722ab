# Each library exposes Logic/: its headers are included by a path that names it ("LAOCore/Volume.h"), so no
# generic name reaches 3D Slicer's include path.
add_subdirectory(LAOCore)
add_subdirectory(LAOIO)
add_subdirectory(LAOGL)
add_subdirectory(LAOPipeline)
add_subdirectory(LAOVTK)

# Slicer-mode facade (vtkSlicerModuleLogic) over lao::Pipeline; standalone builds use the pipeline directly.
if(LAO_SLICER_MODE)
  SlicerMacroBuildModuleLogic(
    NAME vtkSlicerLAOModuleLogic
    EXPORT_DIRECTIVE "VTK_SLICER_LAO_MODULE_LOGIC_EXPORT"
    # MRML/ is configured after Logic/, so its folders are not yet in Slicer_ModuleMRML_INCLUDE_DIRS.
    INCLUDE_DIRECTORIES
      ${PROJECT_SOURCE_DIR}/MRML
      ${PROJECT_BINARY_DIR}/MRML
      ${CMAKE_CURRENT_SOURCE_DIR}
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
