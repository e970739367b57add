# A tiny C++ program built against an installed auvplan (find_package), run by
# the install test (tests/install_test.cmake).
cmake_minimum_required(VERSION 3.25)
project(auvplan_consumer LANGUAGES CXX)
find_package(auvplan REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE auvplan::core)
