# A tiny downstream project: proves find_package(trackdyn) works from an install prefix.
cmake_minimum_required(VERSION 3.25)
project(trackdyn_consumer LANGUAGES CXX)
find_package(trackdyn 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE trackdyn::trackdyn)
