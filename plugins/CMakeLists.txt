# Optional modules behind the plugin interfaces, one per folder.
add_subdirectory(lp)
add_subdirectory(asmt)
add_subdirectory(step)
