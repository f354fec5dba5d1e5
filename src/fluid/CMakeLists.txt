add_library(pourplan_fluid pose_trajectory.cc solids.cc pressure_solver.cc viscosity_solver.cc simulator.cc output.cc tilt_motion.cc outflow.cc)
add_library(pourplan::fluid ALIAS pourplan_fluid)
target_link_libraries(pourplan_fluid PUBLIC pourplan_geometry PRIVATE TBB::tbb)
pourplan_set_warnings(pourplan_fluid)

if(POURPLAN_BUILD_TESTS)
  pourplan_add_test(NAME fluid_unit_test SOURCES test/pose_trajectory_test.cc test/outflow_test.cc test/solids_test.cc test/pressure_solver_test.cc LIBS pourplan_fluid)
  # Physics tests run the simulator for a while: seconds each, labelled so they can be picked.
  pourplan_add_test(NAME fluid_physics_test SOURCES test/simulator_test.cc LIBS pourplan_fluid pourplan_geometry LABELS physics)
  pourplan_add_test(NAME fluid_classic_flows_test SOURCES test/classic_flows_test.cc LIBS pourplan_fluid pourplan_geometry LABELS physics)
endif()
