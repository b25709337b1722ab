# LAOIO suites, included from Testing/Cxx/CMakeLists.txt. The tests use ITK directly (to write synthetic
# DICOM series), so they get ITK's include directories per target rather than through ITK_USE_FILE.
find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKGDCM ITKIOGDCM ITKIONRRD ITKIOMeta
  ITKIONIFTI ITKIOPNG)

add_executable(LAOIOTests ${CMAKE_CURRENT_LIST_DIR}/IOTests.cxx ${CMAKE_CURRENT_LIST_DIR}/VolumeFileTests.cxx
  ${CMAKE_CURRENT_LIST_DIR}/StreamTests.cxx)
target_include_directories(LAOIOTests PRIVATE ${ITK_INCLUDE_DIRS})
target_compile_definitions(LAOIOTests PRIVATE LAO_FUZZ_REGRESSIONS="${PROJECT_SOURCE_DIR}/Testing/Fuzz/regressions")
target_link_libraries(LAOIOTests PRIVATE LAOIO ${ITK_LIBRARIES} GTest::gtest_main)
gtest_discover_tests(LAOIOTests TEST_PREFIX "IO." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(LAOIODataTests ${CMAKE_CURRENT_LIST_DIR}/IODataTests.cxx)
target_include_directories(LAOIODataTests PRIVATE ${ITK_INCLUDE_DIRS})
target_compile_definitions(LAOIODataTests PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(LAOIODataTests PRIVATE LAOIO ${ITK_LIBRARIES} GTest::gtest_main)
gtest_discover_tests(LAOIODataTests TEST_PREFIX "IOData." PROPERTIES LABELS data DISCOVERY_TIMEOUT 60)
