# OpenGL >= 4.3 core through libepoxy; headless contexts through EGL. Knows nothing of VTK or Qt.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

set(LAO_SHADER_FILES
  ${LAO_RESOURCES_DIR}/Shaders/clip_planes.glsl
  ${LAO_RESOURCES_DIR}/Shaders/lao_full.comp
  ${LAO_RESOURCES_DIR}/Shaders/lao_packed.comp
  ${LAO_RESOURCES_DIR}/Shaders/packed_field.glsl
  ${LAO_RESOURCES_DIR}/Shaders/raycast.comp
  ${PROJECT_SOURCE_DIR}/Logic/LAOCore/MultiresConstants.h
)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedFiles.cxx)
string(REPLACE ";" "|" shader_list "${LAO_SHADER_FILES}")
add_custom_command(OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded} "-DFILES=${shader_list}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${LAO_SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding shaders"
  VERBATIM)

add_library(LAOGL STATIC
  GLContext.cxx
  GLProgram.cxx
  GLLAOPass.cxx
  GLPackedLAOPass.cxx
  GLRenderPass.cxx
  GLVolumeTextures.cxx
  ${embedded}
)
target_include_directories(LAOGL PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(LAOGL PUBLIC LAOCore PkgConfig::EPOXY)
target_compile_definitions(LAOGL PRIVATE LAO_SOURCE_SHADER_DIR="${LAO_RESOURCES_DIR}/Shaders")
