# Tests that read ../shared/data find it through LAO_SHARED_DATA (default: the folder beside the checkout).
set(LAO_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Shared CT data folder")

add_executable(LAOCoreTests
  HaloTests.cxx
  LAOErrorTests.cxx
  PhantomTests.cxx
  LAOReferenceTests.cxx
  MultiresTests.cxx
  PackedLAOTests.cxx
  ParametersTests.cxx
  RayDirectionTests.cxx
  StripeTests.cxx
  RendererTests.cxx
)
target_link_libraries(LAOCoreTests PRIVATE LAOCore LAOIO GTest::gtest_main)

add_executable(LAOPipelineTests PipelineTests.cxx PipelineWorkerTests.cxx RelightTests.cxx)
target_link_libraries(LAOPipelineTests PRIVATE LAOPipeline GTest::gtest_main)
gtest_discover_tests(LAOPipelineTests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
gtest_discover_tests(LAOCoreTests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/IOTests.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/IOTests.cmake)
endif()

if(TARGET LAOCliOptions)
  add_executable(LAOCliOptionsTests CliOptionsTests.cxx)
  target_link_libraries(LAOCliOptionsTests PRIVATE LAOCliOptions GTest::gtest_main)
  gtest_discover_tests(LAOCliOptionsTests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()

add_executable(LAOPresetTests PresetTests.cxx)
target_link_libraries(LAOPresetTests PRIVATE LAOIO GTest::gtest_main)
gtest_discover_tests(LAOPresetTests TEST_PREFIX "Preset." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(LAOPresetDataTests PresetDataTests.cxx)
target_compile_definitions(LAOPresetDataTests PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(LAOPresetDataTests PRIVATE LAOIO GTest::gtest_main)
gtest_discover_tests(LAOPresetDataTests TEST_PREFIX "PresetData." PROPERTIES LABELS data DISCOVERY_TIMEOUT 60)

add_executable(LAORenderTests RenderGoldenTests.cxx)
target_compile_definitions(LAORenderTests PRIVATE LAO_BASELINE_DIR="${PROJECT_SOURCE_DIR}/Testing/Data/Baselines")
target_link_libraries(LAORenderTests PRIVATE LAOIO GTest::gtest_main)
gtest_discover_tests(LAORenderTests TEST_PREFIX "Render." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(LAOMultiresDataTests MultiresDataTests.cxx)
target_compile_definitions(LAOMultiresDataTests PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(LAOMultiresDataTests PRIVATE LAOIO GTest::gtest_main)
gtest_discover_tests(LAOMultiresDataTests TEST_PREFIX "MultiresData." PROPERTIES LABELS "data;slow" DISCOVERY_TIMEOUT 60)

# GL suites run headless (EGL) on whatever OpenGL the machine has: llvmpipe here, a GPU elsewhere.
add_executable(LAOGLTests GLTests.cxx)
target_compile_definitions(LAOGLTests PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
target_link_libraries(LAOGLTests PRIVATE LAOGL LAOIO GTest::gtest_main)
gtest_discover_tests(LAOGLTests TEST_PREFIX "GL." PROPERTIES LABELS gl DISCOVERY_TIMEOUT 60)
add_executable(LAOPipelineGLTests PipelineGLTests.cxx)
target_link_libraries(LAOPipelineGLTests PRIVATE LAOPipeline GTest::gtest_main)
gtest_discover_tests(LAOPipelineGLTests PROPERTIES LABELS gl DISCOVERY_TIMEOUT 60)
# Without a GL context the GL suites skip, saying why, instead of failing (forced: no EGL device).
foreach(suite LAOGLTests LAOPipelineGLTests)
  add_test(NAME GL.${suite}SkipWithoutOpenGL COMMAND ${suite})
  set_tests_properties(GL.${suite}SkipWithoutOpenGL PROPERTIES LABELS gl ENVIRONMENT LAO_GL_FAULT=no-device
    PASS_REGULAR_EXPRESSION "no OpenGL here: no headless OpenGL" FAIL_REGULAR_EXPRESSION "FAILED|Failure")
endforeach()

# --- LAOVTK adapters (Logic/LAOVTK): built only when VTK is found. No X server needed (data objects only).
if(TARGET LAOVTK)
  add_executable(LAOVTKAdapterTests VTKAdapterTests.cxx)
  target_compile_definitions(LAOVTKAdapterTests PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
  target_link_libraries(LAOVTKAdapterTests PRIVATE LAOVTK LAOIO GTest::gtest_main)
  gtest_discover_tests(LAOVTKAdapterTests TEST_PREFIX "VTKAdapters." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()
# --- end LAOVTK adapters

# LAO in VTK's GPU ray caster (label vtk): run under xvfb-run when it is there (CI installs it); without an
# X server every test skips saying so.
if(TARGET LAOVTKRendering)
  add_executable(LAOVTKRenderTests VTKRenderTests.cxx)
  target_compile_definitions(LAOVTKRenderTests PRIVATE LAO_SHARED_DATA="${LAO_SHARED_DATA}")
  target_link_libraries(LAOVTKRenderTests PRIVATE LAOVTKRendering LAOPipeline LAOIO GTest::gtest_main)
  lao_add_x_tests(LAOVTKRenderTests "VTK." vtk)
endif()
