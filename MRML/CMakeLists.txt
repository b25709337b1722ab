# vtkMRML*Node adapters over the lao parameter objects (docs/ARCHITECTURE.md, "Slicer layer").
# Standalone builds skip this folder: MRML is not a Debian package and we do not fake it; the state these
# nodes store is tested through lao::LAOParameters in Testing/, and the nodes themselves in Slicer mode.
if(NOT LAO_SLICER_MODE)
  return()
endif()

SlicerMacroBuildModuleMRML(
  NAME vtkSlicerLAOModuleMRML
  EXPORT_DIRECTIVE "VTK_SLICER_LAO_MODULE_MRML_EXPORT"
  # Headers the node's own header includes (Slicer's macros use directory-level include directories).
  INCLUDE_DIRECTORIES
    ${PROJECT_SOURCE_DIR}/Logic
  SRCS
    vtkMRMLLAOParametersNode.cxx
    vtkMRMLLAOParametersNode.h
  TARGET_LIBRARIES
    ${MRML_LIBRARIES}
    vtkSlicerMarkupsModuleMRML
    LAOPipeline
    LAOVTK
  )
