file(GLOB_RECURSE CONSTRAINT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(constraint ${CONSTRAINT_SOURCES})
add_library(constraint::constraint ALIAS constraint)
target_include_directories(constraint PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(constraint PUBLIC Eigen3::Eigen PRIVATE Boost::boost nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(constraint PRIVATE ${CONSTRAINT_WARNING_FLAGS})
set_target_properties(constraint PROPERTIES CXX_VISIBILITY_PRESET default POSITION_INDEPENDENT_CODE ON)
