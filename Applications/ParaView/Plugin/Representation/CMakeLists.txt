# The "LAO Volume" representation: ParaView's image volume representation (delivery, bounds for ordered
# compositing) drawing the project's LAO shading (lao::vtk::LAOVolume, Applications/ParaView/Rendering).
vtk_module_add_module(LAOParaViewRepresentations
  FORCE_STATIC
  CLASSES vtkLAOVolumeRepresentation)
# LAOParaViewRendering is defined later (Rendering/, after the plugin); it brings LAOCore and the filters'
# static module (VTKAdapters.cxx) with it.
vtk_module_link(LAOParaViewRepresentations PRIVATE LAOParaViewRendering)
vtk_module_include(LAOParaViewRepresentations PRIVATE ${LAO_ROOT}/Logic ${CMAKE_CURRENT_SOURCE_DIR}/../Filters)
paraview_add_server_manager_xmls(XMLS ${CMAKE_CURRENT_SOURCE_DIR}/LAOVolumeRepresentation.xml)
