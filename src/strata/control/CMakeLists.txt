strata_add_library(control
  SOURCES mpc_problem.cc mpc_derivatives.cc mpc_solver.cc dense_qp.cc native_solver.cc
          mppi_solver.cc ipopt_solver.cc person_prediction.cc person_prediction_score.cc
          flow_map.cc
          passive_safety.cc experience_policy.cc
          mpc_bench.cc
  PUBLIC_DEPS strata_knowledge strata_hybrid strata_world strata_core Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::IPOPT)

strata_add_test(strata_control_test
  SOURCES test/mpc_problem_test.cc test/mpc_solver_test.cc test/dense_qp_test.cc
          test/person_prediction_test.cc test/flow_map_test.cc test/passive_safety_test.cc
          test/experience_policy_test.cc
          test/alloc_counter.cc test/recorded_tracking_test.cc test/mppi_rollout_test.cc
  DEPS strata_control)
