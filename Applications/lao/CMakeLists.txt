add_executable(lao main.cxx CommandLine.cxx Commands.cxx)
target_link_libraries(lao PRIVATE LAOCore LAOIO LAOPipeline)
install(TARGETS lao RUNTIME DESTINATION bin)
install(DIRECTORY ${LAO_RESOURCES_DIR}/Presets DESTINATION share/lao)
