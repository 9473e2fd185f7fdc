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
  constraint_add_plugin(lp SOURCES src/lp_pruner_clp.cc)
  target_link_libraries(constraint_lp PRIVATE PkgConfig::CLP)
else()
  constraint_add_plugin(lp SOURCES src/lp_pruner_stub.cc)
endif()
