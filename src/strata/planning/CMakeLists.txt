strata_add_library(planning
  SOURCES
    abstraction.cc
    convergence.cc
    dyna_q.cc
    learners.cc
    mdp_file.cc
    model_learner.cc
    person_penalty.cc
    planner.cc
    prioritized_sweeping.cc
    q_experience.cc
    replanner.cc
    table_memory.cc
    time_expanded_dp.cc
    transition_system.cc
    value_iteration.cc
  PUBLIC_DEPS strata_core strata_world strata_hybrid strata_knowledge
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json)

strata_add_test(strata_planning_test
  SOURCES
    test/abstraction_test.cc
    test/convergence_test.cc
    test/learners_test.cc
    test/mdp_file_test.cc
    test/person_penalty_exact_test.cc
    test/person_penalty_test.cc
    test/planner_test.cc
    test/q_experience_test.cc
    test/replanner_test.cc
    test/transition_system_test.cc
    test/value_iteration_test.cc
  DEPS strata_planning strata_scenario Eigen3::Eigen)
