# Optional modules behind the plugin interfaces, one per folder, each made by
# constraint_add_plugin (cmake/ConstraintPlugin.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/ConstraintPlugin.cmake)
add_subdirectory(lp)
add_subdirectory(asmt)
add_subdirectory(step)
