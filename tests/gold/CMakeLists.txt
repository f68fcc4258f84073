# Gold-output regression tests. Each runs one scene of prm/ or
# prm/verification/ (a fast variant where the full scene is slow: coarser
# interface, shorter end time, set by SET) and compares summary.json, the
# counters of solver_statistics.json and a thinned timeseries.csv with the
# gold files in tests/gold/<name>/ by numdiff (compare.sh). A field passes
# if it is within ABS absolutely or REL relatively of the gold.
# scripts/update-golds regenerates the golds and prints what moved.
find_program(NUMDIFF_EXECUTABLE numdiff)
if(NOT NUMDIFF_EXECUTABLE)
  message(FATAL_ERROR "numdiff not found: run scripts/install-deps")
endif()

# livebridge_gold_test(NAME PRM [MPI N] [LABEL fast|slow] [ABS a] [REL r]
#                      [SET "Section/Name=value"]...)
function(livebridge_gold_test name prm)
  cmake_parse_arguments(G "" "MPI;LABEL;ABS;REL" "SET" ${ARGN})
  if(NOT G_MPI)
    set(G_MPI 1)
  endif()
  if(NOT G_LABEL)
    set(G_LABEL fast)
  endif()
  if(NOT G_ABS)
    set(G_ABS 1e-9)
  endif()
  if(NOT G_REL)
    set(G_REL 1e-6)
  endif()
  set(_args)
  foreach(_s ${G_SET})
    list(APPEND _args --set "${_s}")
  endforeach()
  add_test(NAME gold.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare.sh ${name}
            $<TARGET_FILE:livebridge> ${G_MPI} ${MPIEXEC_EXECUTABLE}
            ${G_ABS} ${G_REL} ${CMAKE_CURRENT_SOURCE_DIR}/${name}
            ${CMAKE_CURRENT_BINARY_DIR}/${name}
            ${CMAKE_SOURCE_DIR}/${prm} ${_args}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(gold.${name} PROPERTIES
    LABELS "gold;${G_LABEL}" PROCESSORS ${G_MPI})
endfunction()

# --- reduced levels: the full scenes (milliseconds to a second) ---
livebridge_gold_test(bridge_ode prm/bridge.prm SET "Model/Level=ode")
livebridge_gold_test(bridge_quasistatic prm/bridge.prm
  SET "Model/Level=quasistatic")
livebridge_gold_test(small_bridge_ode prm/small_bridge.prm
  SET "Model/Level=ode")
livebridge_gold_test(small_bridge_quasistatic prm/small_bridge.prm
  SET "Model/Level=quasistatic")
livebridge_gold_test(cylinder_limit_ode prm/cylinder_limit.prm
  SET "Model/Level=ode")

# --- living-bridge scenes at the phase-field level (fast variants) ---
livebridge_gold_test(bridge prm/bridge.prm
  SET "Phase field/Interface width=6" "Mesh/Cells per interface=3"
      "Time/End time=10")
livebridge_gold_test(small_bridge prm/small_bridge.prm LABEL slow
  SET "Phase field/Interface width=6" "Mesh/Cells per interface=3"
      "Time/End time=12")
livebridge_gold_test(cylinder_limit prm/cylinder_limit.prm
  SET "Mesh/Cells per interface=3" "Time/End time=4")
livebridge_gold_test(forced_rupture prm/forced_rupture.prm LABEL slow
  SET "Phase field/Interface width=6" "Mesh/Cells per interface=3")
livebridge_gold_test(single_plate_spreading prm/single_plate_spreading.prm
  LABEL slow
  SET "Phase field/Interface width=6" "Mesh/Cells per interface=3"
      "Time/End time=3")

# --- capillary equilibria and PFHub 1b (prm/verification) ---
livebridge_gold_test(static_bridge prm/verification/static_bridge.prm
  SET "Phase field/Interface width=8")
livebridge_gold_test(sessile_drop prm/verification/sessile_drop.prm
  SET "Phase field/Interface width=8" "Initial condition/Cap radius=50")
livebridge_gold_test(plateau_rayleigh prm/verification/plateau_rayleigh.prm
  SET "Phase field/Interface width=6")
livebridge_gold_test(pfhub_bm1b prm/verification/pfhub_bm1b.prm
  SET "Phase field/Degree=1" "Time/End time=300")
livebridge_gold_test(pfhub_bm1b_reference
  prm/verification/pfhub_bm1b_reference.prm LABEL slow
  SET "Time/End time=20" "Output/Interval=5")
livebridge_gold_test(bridge_3d prm/verification/bridge_3d.prm MPI 2 LABEL slow
  SET "Phase field/Interface width=12" "Time/End time=2e4")
