# lao_add_x_tests(TARGET PREFIX LABEL): registers a GoogleTest executable whose tests need an X server (VTK
# and Qt through GLX). With xvfb-run installed (scripts/bootstrap installs it) every test process runs under
# its own Xvfb (-noreset: the server does not reset between windows); without it the tests skip, saying why.
find_program(XVFB_RUN xvfb-run)
function(lao_add_x_tests target prefix label)
  if(XVFB_RUN)
    set_target_properties(${target} PROPERTIES
      CROSSCOMPILING_EMULATOR "${XVFB_RUN};-a;-s;-screen 0 1280x1024x24 -noreset")
  endif()
  gtest_discover_tests(${target} TEST_PREFIX "${prefix}" PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 120)
endfunction()
