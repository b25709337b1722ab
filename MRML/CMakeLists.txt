# vtkMRML*Node adapters over the lao parameter objects (DESIGN.md, "Why MRML is a thin adapter").
# Standalone builds skip this folder: MRML is not a Debian package and we do not fake it; the state these
# nodes store is tested through lao::LAOParameters in Testing/.
if(NOT LAO_SLICER_MODE)
  return()
endif()

SlicerMacroBuildModuleMRML(
  NAME vtkSlicerLAOModuleMRML
  EXPORT_DIRECTIVE "VTK_SLICER_LAO_MODULE_MRML_EXPORT"
  # For LAOParameters.h; Slicer's macros work with directory-level include_directories().
  INCLUDE_DIRECTORIES ${LAO_SOURCE_DIR}/Logic/Core
  SRCS
    vtkMRMLLAOParametersNode.cxx
    vtkMRMLLAOParametersNode.h
  TARGET_LIBRARIES
    ${MRML_LIBRARIES}
    LAOCore
  )
