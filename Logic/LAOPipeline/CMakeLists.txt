#lao::Pipeline : engine choice, invalidation levels, progressive stepping.Core + GL; no Qt, VTK or ITK.
add_library(LAOPipeline STATIC Pipeline.cxx PipelineWorker.cxx PassFactory.cxx CPUPasses.cxx GLPasses.cxx)
    target_include_directories(LAOPipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} /..)
        target_link_libraries(LAOPipeline PUBLIC LAOCore PRIVATE LAOGL)
            set_target_properties(LAOPipeline PROPERTIES POSITION_INDEPENDENT_CODE ON)
