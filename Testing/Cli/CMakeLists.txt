add_test(NAME CLI.EndToEnd COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli-tests.sh $<TARGET_FILE:lao>)
set_tests_properties(CLI.EndToEnd PROPERTIES LABELS gl TIMEOUT 300) # it runs the GL engine too
if(TARGET lao-viewer)
  add_test(NAME CLI.Viewer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewer-cli-tests.sh $<TARGET_FILE:lao-viewer>
                                   $<TARGET_FILE:lao>)
  set_tests_properties(CLI.Viewer PROPERTIES LABELS unit TIMEOUT 60)
endif()
