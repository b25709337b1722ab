find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(Cxx)
add_subdirectory(Performance)
