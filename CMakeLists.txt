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
find_package(Threads REQUIRED)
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

# ---- the library: one static target per layer, dependencies PRIVATE unless a public header needs them.
# Layers, lowest first (docs/architecture.md): a file's folder is its layer, src/<layer>/ and
# include/trackdyn/<layer>/ (models/planar, models/ride, models/steady are the models layer).
# scripts/check_layers.py (run by the build, target check_layers) fails the build on a wrong-way include.
set(TRACKDYN_LAYERS core io solver terrain contact driveline models scenarios analysis)
foreach(layer ${TRACKDYN_LAYERS})
  file(GLOB_RECURSE TRACKDYN_LAYER_${layer} CONFIGURE_DEPENDS src/${layer}/*.cpp)
endforeach()
foreach(layer ${TRACKDYN_LAYERS})
  add_library(trackdyn_${layer} STATIC ${TRACKDYN_LAYER_${layer}})
  add_library(trackdyn::${layer} ALIAS trackdyn_${layer})
  target_include_directories(trackdyn_${layer} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(trackdyn_${layer} PUBLIC cxx_std_20)
  target_link_libraries(trackdyn_${layer} PRIVATE fmt::fmt $<BUILD_INTERFACE:trackdyn_warnings>)
  set_target_properties(trackdyn_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()
target_link_libraries(trackdyn_io PUBLIC trackdyn_core nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
target_link_libraries(trackdyn_solver PUBLIC trackdyn_core
  PRIVATE Boost::headers ${SUNDIALS_CVODE_LIB} ${SUNDIALS_NVECSERIAL_LIB})
target_include_directories(trackdyn_solver SYSTEM PRIVATE ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(trackdyn_terrain PUBLIC trackdyn_core)
target_link_libraries(trackdyn_contact PUBLIC trackdyn_core trackdyn_terrain)
# The hot loops (friction per wheel or cell, hull passes) take square roots of sums of squares, never
# of negative numbers, and nothing reads errno: without errno the square root is one instruction.
target_compile_options(trackdyn_contact PRIVATE -fno-math-errno)
target_compile_options(trackdyn_models PRIVATE -fno-math-errno)
target_link_libraries(trackdyn_driveline PUBLIC trackdyn_core trackdyn_io)
target_link_libraries(trackdyn_models PUBLIC trackdyn_core trackdyn_solver trackdyn_terrain trackdyn_contact
  trackdyn_driveline PRIVATE Eigen3::Eigen Boost::headers)
target_link_libraries(trackdyn_scenarios PUBLIC trackdyn_models trackdyn_solver trackdyn_io
  PRIVATE Eigen3::Eigen Boost::headers)
target_link_libraries(trackdyn_analysis PUBLIC trackdyn_scenarios trackdyn_models trackdyn_solver trackdyn_io
  PRIVATE Eigen3::Eigen Boost::headers Threads::Threads)
# Version and git commit for provenance: the commit is read at every build (cheap; the header changes
# only when the commit does).
add_custom_target(trackdyn_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/trackdyn_git_commit.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/trackdyn_git_commit.hpp
  COMMENT "Reading the git commit")
add_dependencies(trackdyn_core trackdyn_git_commit)
target_include_directories(trackdyn_core PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(trackdyn_core PRIVATE TRACKDYN_VERSION_STRING="${PROJECT_VERSION}")
# The umbrella target users link: everything.
add_library(trackdyn INTERFACE)
add_library(trackdyn::trackdyn ALIAS trackdyn)
target_link_libraries(trackdyn INTERFACE trackdyn_analysis)
find_program(TRACKDYN_PYTHON_FOR_CHECKS python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/layers.ok
  COMMAND ${TRACKDYN_PYTHON_FOR_CHECKS} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR}/layers.ok
  DEPENDS ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${TRACKDYN_LAYER_core} ${TRACKDYN_LAYER_io} ${TRACKDYN_LAYER_solver}
          ${TRACKDYN_LAYER_terrain} ${TRACKDYN_LAYER_contact} ${TRACKDYN_LAYER_driveline} ${TRACKDYN_LAYER_models}
          ${TRACKDYN_LAYER_scenarios} ${TRACKDYN_LAYER_analysis}
  COMMENT "Checking that no layer includes a higher one")
add_custom_target(check_layers ALL DEPENDS ${PROJECT_BINARY_DIR}/layers.ok)
foreach(layer ${TRACKDYN_LAYERS})
  add_dependencies(trackdyn_${layer} check_layers)
endforeach()

# ---- the Python package: python/trackdyn/ (pure Python: API wrappers, trackdyn.plot) is copied to
# build/python/trackdyn/ beside the compiled module _trackdyn. The CLI's --plot runs
# `python3 -m trackdyn.plot.<name>` with that folder (or the installed one) on PYTHONPATH.
set(TRACKDYN_PYTHON "/usr/bin/python3" CACHE FILEPATH "Debian's python3 (with python3-matplotlib) used for plots")
set(Python3_EXECUTABLE ${TRACKDYN_PYTHON})
find_package(Python3 COMPONENTS Interpreter)
# Debian's python3 searches <prefix>/lib/python3.X/dist-packages for prefix /usr/local.
set(TRACKDYN_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
    "where `cmake --install` puts the trackdyn Python package, relative to the prefix")
file(GLOB_RECURSE TRACKDYN_PY_SOURCES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/python ${PROJECT_SOURCE_DIR}/python/trackdyn/*.py)
set(TRACKDYN_PY_COPIES)
foreach(f ${TRACKDYN_PY_SOURCES})
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_SOURCE_DIR}/python/${f} ${PROJECT_BINARY_DIR}/python/${f}
    DEPENDS ${PROJECT_SOURCE_DIR}/python/${f})
  list(APPEND TRACKDYN_PY_COPIES ${PROJECT_BINARY_DIR}/python/${f})
endforeach()
add_custom_target(trackdyn_python_package ALL DEPENDS ${TRACKDYN_PY_COPIES})

# ---- the command-line tool: its code is a static library, run by the `trackdyn` executable and by the
# Python module (`python -m trackdyn`).
file(GLOB TRACKDYN_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/*.cpp)
list(REMOVE_ITEM TRACKDYN_CLI_SOURCES ${PROJECT_SOURCE_DIR}/apps/main.cpp)
add_library(trackdyn_cli_lib STATIC ${TRACKDYN_CLI_SOURCES})
target_include_directories(trackdyn_cli_lib PUBLIC ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(trackdyn_cli_lib PUBLIC trackdyn PRIVATE fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11
  trackdyn_warnings)
set_target_properties(trackdyn_cli_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(trackdyn_cli_lib PRIVATE
  TRACKDYN_BUILD_PYTHON_DIR="${PROJECT_BINARY_DIR}/python"
  TRACKDYN_INSTALLED_PYTHON_DIR="${CMAKE_INSTALL_PREFIX}/${TRACKDYN_PYTHON_INSTALL_DIR}"
  TRACKDYN_PYTHON="${TRACKDYN_PYTHON}")
add_executable(trackdyn_cli apps/main.cpp)
set_target_properties(trackdyn_cli PROPERTIES OUTPUT_NAME trackdyn)
target_link_libraries(trackdyn_cli PRIVATE trackdyn_cli_lib trackdyn_warnings)
add_dependencies(trackdyn_cli trackdyn_python_package)
# MPI (Debian: libopenmpi-dev, openmpi-bin) only in the executable: `mpirun -np N trackdyn sweep` splits the
# cases across ranks (apps/mpi/mpi_process_group.cpp registers itself with the sweep). Neither the library
# nor the Python module sees MPI; without it the sweep runs on threads in one process.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only (the C++ bindings are deprecated)
find_package(MPI COMPONENTS CXX QUIET)
option(TRACKDYN_WITH_MPI "Build trackdyn sweep with MPI (needs an MPI implementation, e.g. OpenMPI)" ${MPI_CXX_FOUND})
if(TRACKDYN_WITH_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "TRACKDYN_WITH_MPI is ON but no MPI was found (Debian: libopenmpi-dev openmpi-bin)")
  endif()
  target_sources(trackdyn_cli PRIVATE apps/mpi/mpi_process_group.cpp)
  target_link_libraries(trackdyn_cli PRIVATE MPI::MPI_CXX fmt::fmt)
  set(TRACKDYN_HAVE_MPI ON)
endif()

# ---- the C interface (include/trackdyn/trackdyn.h, docs/cosimulation.md): one shared library that holds the
# whole library and exports only the td_* functions.
add_library(trackdyn_c SHARED capi/trackdyn_c.cpp)
add_library(trackdyn::trackdyn_c ALIAS trackdyn_c)
target_include_directories(trackdyn_c PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trackdyn_c PRIVATE trackdyn fmt::fmt trackdyn_warnings)
set_target_properties(trackdyn_c PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_options(trackdyn_c PRIVATE -Wl,--exclude-libs,ALL)
if(NOT TRACKDYN_SANITIZE AND NOT TRACKDYN_FUZZ)
  target_link_options(trackdyn_c PRIVATE -Wl,--no-undefined)
endif()
# The FMI 2.0 co-simulation FMU's binary (capi/fmu.cpp): `trackdyn fmu` copies it into binaries/linux64/ of
# the FMU it packages (with zip), beside the resolved scenario in resources/.
add_library(trackdyn_fmu SHARED capi/fmu.cpp)
target_link_libraries(trackdyn_fmu PRIVATE trackdyn fmt::fmt trackdyn_warnings)
set_target_properties(trackdyn_fmu PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(trackdyn_fmu PRIVATE -Wl,--exclude-libs,ALL)
if(NOT TRACKDYN_SANITIZE AND NOT TRACKDYN_FUZZ)
  target_link_options(trackdyn_fmu PRIVATE -Wl,--no-undefined)
endif()
install(TARGETS trackdyn_fmu LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/trackdyn)
find_program(TRACKDYN_ZIP_PROGRAM zip)
if(NOT TRACKDYN_ZIP_PROGRAM)
  set(TRACKDYN_ZIP_PROGRAM /usr/bin/zip)
  message(STATUS "trackdyn: zip not found (Debian: zip); `trackdyn fmu` will report it")
endif()
target_compile_definitions(trackdyn_cli_lib PRIVATE
  TRACKDYN_FMU_BUILD_BINARY="$<TARGET_FILE:trackdyn_fmu>"
  TRACKDYN_FMU_INSTALLED_BINARY="${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/trackdyn/trackdyn_fmu.so"
  TRACKDYN_ZIP="${TRACKDYN_ZIP_PROGRAM}")
add_dependencies(trackdyn_cli_lib trackdyn_fmu)
# pkg-config file, relocatable (its prefix is found from its own folder).
file(RELATIVE_PATH TRACKDYN_PC_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
configure_file(cmake/trackdyn.pc.in ${PROJECT_BINARY_DIR}/trackdyn.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/trackdyn.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Python bindings against Debian's own python3 (where apt puts numpy and matplotlib).
option(TRACKDYN_BUILD_PYTHON "Build the pybind11 module" ON)
if(TRACKDYN_BUILD_PYTHON AND NOT TRACKDYN_SANITIZE)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG)
  if(Python3_FOUND AND pybind11_FOUND)
    pybind11_add_module(_trackdyn NO_EXTRAS python/bindings.cpp)
    target_link_libraries(_trackdyn PRIVATE trackdyn trackdyn_cli_lib trackdyn_warnings)
    set_target_properties(_trackdyn PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/trackdyn)
    add_dependencies(_trackdyn trackdyn_python_package)
    install(TARGETS _trackdyn LIBRARY DESTINATION ${TRACKDYN_PYTHON_INSTALL_DIR}/trackdyn)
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
install(TARGETS trackdyn trackdyn_core trackdyn_io trackdyn_solver trackdyn_terrain trackdyn_contact trackdyn_driveline
  trackdyn_models trackdyn_scenarios trackdyn_analysis EXPORT trackdynTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS trackdyn_c EXPORT trackdynTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS trackdyn_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/trackdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY python/trackdyn DESTINATION ${TRACKDYN_PYTHON_INSTALL_DIR} FILES_MATCHING PATTERN "*.py")
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/trackdyn/examples)
install(EXPORT trackdynTargets NAMESPACE trackdyn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trackdyn)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/trackdynConfig.cmake.in
  ${PROJECT_BINARY_DIR}/trackdynConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trackdyn)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/trackdynConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/trackdyn)
install(FILES ${PROJECT_BINARY_DIR}/trackdynConfig.cmake ${PROJECT_BINARY_DIR}/trackdynConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trackdyn)
