riskplan_add_test(primitives_tests
  SOURCES
    primitive_test.cpp
    trajectory_test.cpp
    feasibility_test.cpp
  DEPS riskplan::primitives)
