add_library(pourplan_planner problem.cc evaluate.cc terms.cc admm_qp_solver.cc ipm_qp_solver.cc banded_kkt.cc sqp.cc planner.cc trajectory.cc)
add_library(pourplan::planner ALIAS pourplan_planner)
target_link_libraries(pourplan_planner PUBLIC pourplan_model pourplan_robot pourplan_geometry PRIVATE TBB::tbb)
pourplan_set_warnings(pourplan_planner)

# Ipopt as the outside reference (tests and bench only).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(pourplan_planner_ipopt ipopt/ipopt_solvers.cc)
target_include_directories(pourplan_planner_ipopt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ipopt)
target_link_libraries(pourplan_planner_ipopt PUBLIC pourplan_planner PRIVATE PkgConfig::IPOPT)
pourplan_set_warnings(pourplan_planner_ipopt)

if(POURPLAN_BUILD_TESTS)
  # The tests build their problems from scene files through the scene module (a test-only
  # dependency: the planner library itself never includes scene headers).
  pourplan_add_test(NAME planner_test
                    SOURCES test/qp_solver_test.cc test/lm_damping_test.cc test/derivative_test.cc test/trajectory_test.cc
                    LIBS pourplan_planner pourplan_planner_ipopt pourplan_scene)
  pourplan_add_test(NAME planner_plan_test SOURCES test/plan_test.cc LIBS pourplan_planner pourplan_scene
                    LABELS integration)
endif()
