strata_add_library(planning
  SOURCES
    abstraction.cc
    convergence.cc
    learners.cc
    mdp_file.cc
    person_penalty.cc
    planner.cc
    q_experience.cc
    replanner.cc
    transition_system.cc
    value_iteration.cc
  PUBLIC_DEPS strata_core strata_world strata_hybrid strata_knowledge
  PRIVATE_DEPS yaml-cpp)
