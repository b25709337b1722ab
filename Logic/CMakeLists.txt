add_subdirectory(Core)
add_subdirectory(IO)
add_subdirectory(GL)
add_subdirectory(Pipeline)
add_subdirectory(VTK)

# Slicer-mode facade (vtkSlicerModuleLogic); standalone builds use Core/IO directly.
if(LAO_SLICER_MODE)
  SlicerMacroBuildModuleLogic(
    NAME vtkSlicerLAOModuleLogic
    EXPORT_DIRECTIVE "VTK_SLICER_LAO_MODULE_LOGIC_EXPORT"
    # MRML/ is configured after Logic/, so its folders are not yet in Slicer_ModuleMRML_INCLUDE_DIRS.
    INCLUDE_DIRECTORIES
      ${LAO_SOURCE_DIR}/MRML
      ${LAO_BINARY_DIR}/MRML
      ${CMAKE_CURRENT_SOURCE_DIR}/Core
    SRCS
      vtkSlicerLAOLogic.cxx
      vtkSlicerLAOLogic.h
    TARGET_LIBRARIES
      vtkSlicerLAOModuleMRML
      LAOCore
    )
endif()
