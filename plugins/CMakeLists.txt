# Optional modules behind the plugin interfaces, one per folder.
add_subdirectory(lp)
