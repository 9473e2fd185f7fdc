# A C++ host of the installed package: find_package(constraint) and nothing from the tree.
cmake_minimum_required(VERSION 3.20)
project(constraint_cxx_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(constraint 0.1 REQUIRED)
add_executable(cxx_consumer main.cc)
target_link_libraries(cxx_consumer PRIVATE constraint::constraint constraint::lp constraint::asmt)
