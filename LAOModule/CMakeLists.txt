# qSlicerLAOModule: the Slicer loadable module. Standalone builds skip it (there is no Slicer to load it);
# Applications/ provides the CLI and viewer instead.
if(NOT LAO_SLICER_MODE)
  return()
endif()

set(MODULE_NAME LAO) # Slicer's macros derive the IDE folder from it

slicerMacroBuildLoadableModule(
  NAME ${MODULE_NAME}
  TITLE "Local Ambient Occlusion"
  EXPORT_DIRECTIVE "Q_SLICER_QTMODULES_LAO_EXPORT"
  # Logic/ and MRML/ are sibling folders, not Slicer's usual module subfolders.
  INCLUDE_DIRECTORIES
    ${LAO_SOURCE_DIR}/Logic
    ${LAO_BINARY_DIR}/Logic
    ${LAO_SOURCE_DIR}/MRML
    ${LAO_BINARY_DIR}/MRML
    ${LAO_SOURCE_DIR}/Logic/Core
  SRCS
    qSlicerLAOModule.cxx
    qSlicerLAOModule.h
    qSlicerLAOModuleWidget.cxx
    qSlicerLAOModuleWidget.h
  MOC_SRCS
    qSlicerLAOModule.h
    qSlicerLAOModuleWidget.h
  UI_SRCS
    ${LAO_RESOURCES_DIR}/UI/qSlicerLAOModuleWidget.ui
  TARGET_LIBRARIES
    vtkSlicerLAOModuleLogic
    vtkSlicerLAOModuleMRML
  WITH_GENERIC_TESTS
  )
