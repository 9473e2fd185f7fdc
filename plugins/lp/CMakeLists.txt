# The thesis's LP pruner (§3.2.1) on CoinOR Clp. Built as the real pruner when
# CONSTRAINT_WITH_CLP is ON and Clp is found, otherwise as a stub that registers "lp"
# as unavailable with the reason (so asking for it explains what is missing).
set(CONSTRAINT_LP_HAVE_CLP OFF)
if(CONSTRAINT_WITH_CLP)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(CLP IMPORTED_TARGET clp)
  endif()
  if(CLP_FOUND)
    set(CONSTRAINT_LP_HAVE_CLP ON)
  else()
    message(WARNING "CoinOR Clp not found (pkg-config module clp): the LP pruner is built as a stub")
  endif()
endif()

if(CONSTRAINT_LP_HAVE_CLP)
  add_library(constraint_lp src/lp_pruner_clp.cc)
  target_link_libraries(constraint_lp PRIVATE PkgConfig::CLP)
else()
  add_library(constraint_lp src/lp_pruner_stub.cc)
endif()
add_library(constraint::lp ALIAS constraint_lp)
target_include_directories(constraint_lp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(constraint_lp PUBLIC constraint::constraint)
target_compile_options(constraint_lp PRIVATE ${CONSTRAINT_WARNING_FLAGS})
set_target_properties(constraint_lp PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME lp
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
install(TARGETS constraint_lp EXPORT constraintTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
