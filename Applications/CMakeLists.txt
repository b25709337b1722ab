add_subdirectory(lao)
