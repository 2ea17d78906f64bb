# A tiny downstream project: proves find_package(trackdyn) works from an install prefix, for the C++
# library and for the C interface (the installed C example, docs/cosimulation.md).
cmake_minimum_required(VERSION 3.25)
project(trackdyn_consumer LANGUAGES C CXX)
find_package(trackdyn 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE trackdyn::trackdyn)
add_executable(c_speed_controller ${CMAKE_PREFIX_PATH}/share/trackdyn/examples/c/cletrac_speed_controller.c)
set_target_properties(c_speed_controller PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(c_speed_controller PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(c_speed_controller PRIVATE trackdyn::trackdyn_c m)
