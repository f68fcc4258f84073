# Unit and verification tests (GoogleTest) plus command-line tests.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB LIVEBRIDGE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
# deal.II's parallel classes need MPI: a main that initialises it.
add_executable(livebridge_tests ${LIVEBRIDGE_TEST_SOURCES}
  ${CMAKE_CURRENT_SOURCE_DIR}/phase_field/gtest_mpi_main.cc)
target_link_libraries(livebridge_tests livebridge_core GTest::gtest)
target_compile_definitions(livebridge_tests PRIVATE
  LIVEBRIDGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_setup_target(livebridge_tests)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(livebridge_tests PRIVATE -g0)
endif()
gtest_discover_tests(livebridge_tests
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS "unit;fast"
  DISCOVERY_TIMEOUT 60)

add_test(NAME cli_bad_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:livebridge>
          ${CMAKE_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME parameter_docs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_parameter_docs.sh
          $<TARGET_FILE:livebridge> ${CMAKE_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# 60 s of mutated parameter files and command lines, fixed seed
# (tests/fuzz_cli.py --budget N --seed S for a longer campaign)
add_test(NAME cli_fuzz
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_cli.py
          $<TARGET_FILE:livebridge> ${CMAKE_SOURCE_DIR} --seed 1 --budget 60
          --timeout 120 --work ${CMAKE_CURRENT_BINARY_DIR}/output/cli_fuzz
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_bad_input parameter_docs PROPERTIES LABELS "cli;fast")
set_tests_properties(cli_fuzz PROPERTIES LABELS "cli;fast" TIMEOUT 400)

# Phase-field core: GoogleTest with an MPI-initialising main, so
# the same executable also runs under mpirun.
file(GLOB LIVEBRIDGE_PF_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/phase_field/test_*.cc)
add_executable(livebridge_pf_tests ${LIVEBRIDGE_PF_TEST_SOURCES}
  ${CMAKE_CURRENT_SOURCE_DIR}/phase_field/gtest_mpi_main.cc)
target_link_libraries(livebridge_pf_tests livebridge_core GTest::gtest)
# meshes/*.geo are meshed at build time into ${CMAKE_BINARY_DIR}/meshes
target_compile_definitions(livebridge_pf_tests PRIVATE
  LIVEBRIDGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  LIVEBRIDGE_MESH_DIR="${CMAKE_BINARY_DIR}/meshes")
if(TARGET meshes)
  add_dependencies(livebridge_pf_tests meshes)
endif()
deal_ii_setup_target(livebridge_pf_tests)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(livebridge_pf_tests PRIVATE -g0)
endif()
gtest_discover_tests(livebridge_pf_tests
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  TEST_PREFIX "pf."
  PROPERTIES LABELS "phasefield;slow"
  DISCOVERY_TIMEOUT 60)
add_test(NAME pf.np2_equals_np1
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/phase_field/np2_equals_np1.sh
          ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:livebridge> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/output/np2_equals_np1
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(pf.np2_equals_np1 PROPERTIES
  LABELS "phasefield;fast" PROCESSORS 2)
add_test(NAME pf.np2_living_bridge
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/phase_field/np2_living_bridge.sh
          ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:livebridge> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/output/np2_living_bridge
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(pf.np2_living_bridge PROPERTIES
  LABELS "phasefield;fast" PROCESSORS 2 TIMEOUT 300)

# Checkpoint/restart: resumed runs (after SIGKILL at several points, on 1
# and 2 ranks, after SIGTERM) give the rows of uninterrupted ones.
add_test(NAME checkpoint_restart
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_test.sh
          ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:livebridge> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/output/checkpoint_restart
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(checkpoint_restart PROPERTIES
  LABELS "phasefield;fast" PROCESSORS 2 TIMEOUT 600)

# Output/Format = hdf5 on 1 and 2 ranks, read back with h5py.
add_test(NAME hdf5_output
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hdf5_output_test.sh
          ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:livebridge> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/output/hdf5_output
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(hdf5_output PROPERTIES
  LABELS "phasefield;fast" PROCESSORS 2 TIMEOUT 400)

# The fields of a living bridge's solution files, its film series and the
# pictures drawn from them (postprocess/pictures.py).
add_test(NAME pictures
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pictures_test.sh
          $<TARGET_FILE:livebridge> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/output/pictures
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(pictures PROPERTIES
  LABELS "phasefield;fast" TIMEOUT 400)

# The same for a few steps of a 3D bridge: the planar film series on both
# plates and the pictures sampled through the volume.
add_test(NAME pictures_3d
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pictures_3d_test.sh
          $<TARGET_FILE:livebridge> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/output/pictures_3d
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(pictures_3d PROPERTIES
  LABELS "phasefield;slow" TIMEOUT 700)

# The stability workflow (Snakemake) on a small grid at the reduced levels.
add_test(NAME workflow_stability
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow_test.sh
          $<TARGET_FILE:livebridge> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/output/workflow_stability
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(workflow_stability PROPERTIES
  LABELS "cli;fast" PROCESSORS 2 TIMEOUT 300)

# The calibration workflow (Snakemake) on two parameter sets.
add_test(NAME workflow_calibration
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow_calibration_test.sh
          $<TARGET_FILE:livebridge> ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/output/workflow_calibration
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(workflow_calibration PROPERTIES
  LABELS "cli;fast" PROCESSORS 2 TIMEOUT 400)

# Sources formatted as .clang-format says.
find_program(CLANG_FORMAT_EXECUTABLE clang-format)
if(CLANG_FORMAT_EXECUTABLE)
  add_test(NAME clang_format
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh
            ${CLANG_FORMAT_EXECUTABLE} ${CMAKE_SOURCE_DIR})
  set_tests_properties(clang_format PROPERTIES LABELS "style;fast")
endif()

# Gold-output regression tests of the scenes.
add_subdirectory(gold)

# Every run saves what made it (parameters.prm, run_info.json).
add_test(NAME run_record
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_record_test.sh
          $<TARGET_FILE:livebridge> ${CMAKE_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# postprocess/livebridge_io.py against real runs (system Python).
add_test(NAME postprocess_io
  COMMAND /usr/bin/python3
          ${CMAKE_CURRENT_SOURCE_DIR}/postprocess/test_livebridge_io.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(postprocess_io PROPERTIES
  ENVIRONMENT "LIVEBRIDGE=$<TARGET_FILE:livebridge>")
set_tests_properties(run_record postprocess_io PROPERTIES LABELS "cli;fast")
