# The sources of LAO in VTK's GPU ray caster and its embedded shading (cmake/EmbedFiles.cmake): one list for
# Logic/LAOVTK (against Debian's VTK) and the ParaView plugin's build (the same sources against ParaView's).
set(LAO_VTK_RENDERING_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/LAOPresentation.cxx
  ${CMAKE_CURRENT_LIST_DIR}/LAOVolumeRendering.cxx
  ${CMAKE_CURRENT_LIST_DIR}/DisplayCheck.cxx)
set(_lao_vtk_root ${CMAKE_CURRENT_LIST_DIR}/../..)

# Sets `out` to a generated .cxx holding the shading (namespace lao::vtk, header LAOVTK/VTKEmbeddedFiles.h).
function(lao_embed_vtk_shading out)
  set(shaders ${_lao_vtk_root}/Resources/Shaders/vtk_lao_shading_dec.glsl
    ${_lao_vtk_root}/Resources/Shaders/vtk_lao_shading_impl.glsl)
  set(embedded ${CMAKE_CURRENT_BINARY_DIR}/VTKEmbeddedFiles.cxx)
  string(REPLACE ";" "|" shader_list "${shaders}")
  add_custom_command(OUTPUT ${embedded}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded} "-DFILES=${shader_list}" -DNAMESPACE=lao::vtk
      -DHEADER=LAOVTK/VTKEmbeddedFiles.h -P ${_lao_vtk_root}/cmake/EmbedFiles.cmake
    DEPENDS ${shaders} ${_lao_vtk_root}/cmake/EmbedFiles.cmake
    COMMENT "Embedding the VTK shading"
    VERBATIM)
  set(${out} ${embedded} PARENT_SCOPE)
endfunction()
