# Tests that read ../shared/data find it through LAO_SHARED_DATA (default: the folder beside the checkout).
set(LAO_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Shared CT data folder")

add_executable(LAOCoreTests
  LAOReferenceTests.cxx
  ParametersTests.cxx
  RayDirectionTests.cxx
  RendererTests.cxx
)
target_link_libraries(LAOCoreTests PRIVATE LAOCore GTest::gtest_main)
gtest_discover_tests(LAOCoreTests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/IOTests.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/IOTests.cmake)
endif()
