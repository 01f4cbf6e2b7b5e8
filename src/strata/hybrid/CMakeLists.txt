strata_add_library(hybrid
  SOURCES robot.cc automaton.cc robot_automaton.cc person.cc person_model.cc route_walker.cc
          social_force.cc stop_and_go.cc recorded_path.cc recorded_walker.cc
  PUBLIC_DEPS strata_core strata_world)

strata_add_test(strata_hybrid_test
  SOURCES test/robot_test.cc test/automaton_test.cc test/robot_automaton_test.cc test/person_test.cc
          test/person_model_test.cc test/recorded_path_test.cc
  DEPS strata_hybrid)
