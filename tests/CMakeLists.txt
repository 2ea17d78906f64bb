find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB TRACKDYN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# The CLI's library too: its option parsing, output naming and temp-file registry have unit tests.
add_executable(trackdyn_tests ${TRACKDYN_TEST_SOURCES})
target_link_libraries(trackdyn_tests PRIVATE trackdyn trackdyn_cli_lib trackdyn_c GTest::gtest_main trackdyn_warnings fmt::fmt)
target_compile_definitions(trackdyn_tests PRIVATE
  TRACKDYN_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  TRACKDYN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(trackdyn_tests DISCOVERY_TIMEOUT 60)

# CLI behaviour (exit codes, messages, no half-written output) and documentation drift.
find_program(BASH bash REQUIRED)
add_test(NAME cli.contract COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:trackdyn_cli> ${PROJECT_SOURCE_DIR})
# shear_cells diagnostics: run --cell-maps, study classic-divergence.
add_test(NAME cli.shear_cells COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/cli_shear_cells_test.sh $<TARGET_FILE:trackdyn_cli> ${PROJECT_SOURCE_DIR})
# soft_soil contact: soil columns, immobilised (exit 3), bad soil input (exit 2), bundled soft-soil scenarios.
add_test(NAME cli.soft_soil COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/cli_soft_soil_test.sh $<TARGET_FILE:trackdyn_cli> ${PROJECT_SOURCE_DIR})
# Hostile inputs (issue 7): each ends in exit 0, 2 or 3 with a message naming file and field, in < 10 s.
add_test(NAME cli.hardening COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/cli_hardening_test.sh $<TARGET_FILE:trackdyn_cli> ${PROJECT_SOURCE_DIR})
# Reproducers of the hostile-input campaign (issue 19): each answers within 5 s naming the parameter.
add_test(NAME cli.hostile COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/cli_hostile_test.sh $<TARGET_FILE:trackdyn_cli> ${PROJECT_SOURCE_DIR})

# `trackdyn fmu`: the archive's contents and model description, bad input.
add_test(NAME cli.fmu COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/cli_fmu_test.sh $<TARGET_FILE:trackdyn_cli> ${PROJECT_SOURCE_DIR})

# `trackdyn sweep`: outputs, per-case status, bad study files, threads; with MPI, two ranks = one process.
add_test(NAME cli.sweep COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep_test.sh $<TARGET_FILE:trackdyn_cli> ${PROJECT_SOURCE_DIR})
if(TRACKDYN_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME cli.sweep_mpi COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep_test.sh $<TARGET_FILE:trackdyn_cli>
    ${PROJECT_SOURCE_DIR} ${MPIEXEC_EXECUTABLE})
endif()

# find_package(trackdyn) from an install prefix, used by a tiny consumer project.
if(NOT TRACKDYN_SANITIZE)
  add_test(NAME package.consumer COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
endif()

if(TRACKDYN_HAVE_PYTHON)
  # The package's pytest suite (tests/python/test_*.py) against the build's package folder.
  add_test(NAME python.pytest COMMAND ${TRACKDYN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 600 LABELS python ENVIRONMENT
    "TRACKDYN_PYTHONPATH=${PROJECT_BINARY_DIR}/python;TRACKDYN_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples;TRACKDYN_CLI=$<TARGET_FILE:trackdyn_cli>;TRACKDYN_EXPECTED_VERSION=${PROJECT_VERSION};PYTHONDONTWRITEBYTECODE=1")
  # Every sh, python and yaml block of README.md and the user docs runs (or carries a counted skip marker).
  if(NOT TRACKDYN_SANITIZE)
    add_test(NAME docs.code_blocks COMMAND ${TRACKDYN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/doc_blocks.py
      ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
    set_tests_properties(docs.code_blocks PROPERTIES TIMEOUT 600 LABELS python ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
  endif()
  # `pip install --no-build-isolation .` into a temporary venv (--system-site-packages), then import it.
  add_test(NAME python.pip_install COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install_test.sh
    ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${TRACKDYN_PYTHON} ${PROJECT_VERSION})
  # Alone: its CMake step relinks the module and the CLI in this build folder when they are out of date
  # (e.g. after a commit, which changes the embedded git commit), under the tests that run them.
  set_tests_properties(python.pip_install PROPERTIES TIMEOUT 900 LABELS "python;slow" RUN_SERIAL TRUE)
endif()
