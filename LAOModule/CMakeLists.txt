# qSlicerLAOModule: the Slicer loadable module. Standalone builds skip it (there is no Slicer to load it);
# Applications/ provides the CLI and viewer instead.
if(NOT LAO_SLICER_MODE)
  return()
endif()
# A Slicer library subset without its Qt tier (CTK, qSlicerBaseQTGUI) cannot host the module.
if(Slicer_SUBSET AND NOT Slicer_SUBSET_QT)
  message(STATUS "LAO: the Qt module (LAOModule/) needs Slicer's Qt libraries (CTK, qSlicerBase); this "
                 "Slicer library subset has none (build its qt stage): skipped")
  return()
endif()

set(MODULE_NAME LAO) # Slicer's macros derive the IDE folder from it

slicerMacroBuildLoadableModule(
  NAME ${MODULE_NAME}
  TITLE "Local Ambient Occlusion"
  EXPORT_DIRECTIVE "Q_SLICER_QTMODULES_LAO_EXPORT"
  # Logic/ and MRML/ are sibling folders, not Slicer's usual module subfolders.
  INCLUDE_DIRECTORIES
    ${PROJECT_SOURCE_DIR}/Logic
    ${PROJECT_BINARY_DIR}/Logic
    ${PROJECT_SOURCE_DIR}/MRML
    ${PROJECT_BINARY_DIR}/MRML
    ${PROJECT_SOURCE_DIR}/Widgets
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
  RESOURCES
    ${LAO_RESOURCES_DIR}/qSlicerLAOModule.qrc
  TARGET_LIBRARIES
    vtkSlicerLAOModuleLogic
    vtkSlicerLAOModuleMRML
    LAOWidgets
    LAOIO
  WITH_GENERIC_TESTS
  )
