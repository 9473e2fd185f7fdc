find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE CONSTRAINT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(constraint_tests ${CONSTRAINT_TEST_SOURCES})
target_link_libraries(constraint_tests PRIVATE constraint::constraint GTest::gtest_main GTest::gmock fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(constraint_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(constraint_tests PRIVATE ${CONSTRAINT_WARNING_FLAGS})
target_compile_definitions(constraint_tests PRIVATE
  CONSTRAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  CONSTRAINT_CLI="$<TARGET_FILE:constraint_cli>")
add_dependencies(constraint_tests constraint_cli)
gtest_discover_tests(constraint_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
