cmake_minimum_required(VERSION 3.25)
project(trackdyn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TRACKDYN_WERROR "Treat warnings in project code as errors" OFF)
option(TRACKDYN_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TRACKDYN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TRACKDYN_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(TRACKDYN_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; instruments the whole build)" OFF)

include(GNUInstallDirs)

find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
# SUNDIALS CVODE (Debian's libsundials-dev ships no CMake package): the implicit integrator.
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
find_library(SUNDIALS_CVODE_LIB sundials_cvode REQUIRED)
find_library(SUNDIALS_NVECSERIAL_LIB sundials_nvecserial REQUIRED)

# Warnings apply to project targets only (never to third-party headers, which are SYSTEM).
add_library(trackdyn_warnings INTERFACE)
target_compile_options(trackdyn_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(TRACKDYN_WERROR)
  target_compile_options(trackdyn_warnings INTERFACE -Werror)
endif()
if(TRACKDYN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(TRACKDYN_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

file(GLOB_RECURSE TRACKDYN_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(trackdyn STATIC ${TRACKDYN_SOURCES})
add_library(trackdyn::trackdyn ALIAS trackdyn)
target_include_directories(trackdyn PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(trackdyn PUBLIC cxx_std_20)
target_link_libraries(trackdyn
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp fmt::fmt Boost::headers ${SUNDIALS_CVODE_LIB} ${SUNDIALS_NVECSERIAL_LIB}
          $<BUILD_INTERFACE:trackdyn_warnings>)
target_include_directories(trackdyn SYSTEM PRIVATE ${SUNDIALS_INCLUDE_DIR})
set_target_properties(trackdyn PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Where the CLI finds its plotting script: next to the sources in the build tree, in share/ when installed.
set(TRACKDYN_PYTHON "/usr/bin/python3" CACHE FILEPATH "Debian's python3 (with python3-matplotlib) used for plots")

file(GLOB TRACKDYN_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
add_executable(trackdyn_cli ${TRACKDYN_CLI_SOURCES})
set_target_properties(trackdyn_cli PROPERTIES OUTPUT_NAME trackdyn)
target_link_libraries(trackdyn_cli PRIVATE trackdyn fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11 trackdyn_warnings)
target_compile_definitions(trackdyn_cli PRIVATE
  TRACKDYN_SOURCE_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python"
  TRACKDYN_INSTALLED_PYTHON_DIR="${CMAKE_INSTALL_FULL_DATADIR}/trackdyn/python"
  TRACKDYN_PYTHON="${TRACKDYN_PYTHON}")

# Python bindings against Debian's own python3 (where apt puts numpy and matplotlib).
option(TRACKDYN_BUILD_PYTHON "Build the pybind11 module" ON)
if(TRACKDYN_BUILD_PYTHON AND NOT TRACKDYN_SANITIZE)
  set(Python3_EXECUTABLE ${TRACKDYN_PYTHON})
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG)
  if(Python3_FOUND AND pybind11_FOUND)
    pybind11_add_module(_trackdyn NO_EXTRAS python/bindings.cpp)
    target_link_libraries(_trackdyn PRIVATE trackdyn trackdyn_warnings)
    set_target_properties(_trackdyn PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/trackdyn)
    configure_file(python/trackdyn/__init__.py ${PROJECT_BINARY_DIR}/python/trackdyn/__init__.py COPYONLY)
    set(TRACKDYN_HAVE_PYTHON ON)
  else()
    message(STATUS "trackdyn: python3-dev or pybind11-dev missing, no Python module")
  endif()
endif()

if(TRACKDYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TRACKDYN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TRACKDYN_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install / package ----
install(TARGETS trackdyn EXPORT trackdynTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS trackdyn_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/trackdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY python/ DESTINATION ${CMAKE_INSTALL_DATADIR}/trackdyn/python FILES_MATCHING PATTERN "*.py")
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/trackdyn/examples)
install(EXPORT trackdynTargets NAMESPACE trackdyn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trackdyn)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/trackdynConfig.cmake.in
  ${PROJECT_BINARY_DIR}/trackdynConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trackdyn)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/trackdynConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/trackdynConfig.cmake ${PROJECT_BINARY_DIR}/trackdynConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trackdyn)
