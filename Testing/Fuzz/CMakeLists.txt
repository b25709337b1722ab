# Fuzz targets of the parsers of user-supplied input (scripts/fuzz runs them). With -DLAO_FUZZ=ON (clang,
# ASan + UBSan) each is also a libFuzzer binary lao-fuzz-<target>; in every build the same target runs over
# its regression inputs (regressions/<target>/: seeds and every input a fuzz run found a problem with) as
# an ordinary test.
set(LAO_FUZZ_TARGETS FuzzParameters FuzzSlicerPresets FuzzVolumeFile FuzzDicom)
foreach(t ${LAO_FUZZ_TARGETS})
  if(LAO_FUZZ)
    add_executable(lao-fuzz-${t} ${t}.cxx)
    target_link_libraries(lao-fuzz-${t} PRIVATE LAOIO)
    target_link_options(lao-fuzz-${t} PRIVATE -fsanitize=fuzzer)
  endif()
  add_executable(lao-regress-${t} ${t}.cxx RegressionMain.cxx)
  target_link_libraries(lao-regress-${t} PRIVATE LAOIO)
  add_test(NAME Fuzz.${t}Regressions COMMAND lao-regress-${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  set_tests_properties(Fuzz.${t}Regressions PROPERTIES LABELS unit)
endforeach()
