# The LAO Light filter, wrapped for ParaView's server manager. Its header is generated: the parameter setters
# and the XML's properties come from the field table (ParameterProperties.cxx).
set(header ${CMAKE_CURRENT_BINARY_DIR}/vtkLAOLightFilter.h)
set(xml ${CMAKE_CURRENT_BINARY_DIR}/LAOLightFilter.xml)
add_custom_command(OUTPUT ${header} ${xml}
  COMMAND lao-paraview-properties ${CMAKE_CURRENT_SOURCE_DIR}/vtkLAOLightFilter.h.in ${header}
    ${CMAKE_CURRENT_SOURCE_DIR}/LAOLightFilter.xml.in ${xml}
  DEPENDS lao-paraview-properties ${CMAKE_CURRENT_SOURCE_DIR}/vtkLAOLightFilter.h.in
    ${CMAKE_CURRENT_SOURCE_DIR}/LAOLightFilter.xml.in
  COMMENT "Generating the LAO Light filter's parameter properties from the field table"
  VERBATIM)
add_custom_target(LAOParaViewProperties DEPENDS ${header} ${xml})

vtk_module_add_module(LAOParaViewFilters
  FORCE_STATIC
  SOURCES vtkLAOLightFilter.cxx ${LAO_ROOT}/Logic/LAOVTK/VTKAdapters.cxx
  HEADERS ${header})
add_dependencies(LAOParaViewFilters LAOParaViewProperties)
vtk_module_link(LAOParaViewFilters PRIVATE LAOCore LAOPresets)
vtk_module_include(LAOParaViewFilters PRIVATE ${LAO_ROOT}/Logic)
paraview_add_server_manager_xmls(XMLS ${xml})
