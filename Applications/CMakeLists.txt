add_subdirectory(lao)
add_subdirectory(lao-viewer)
