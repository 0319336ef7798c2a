# Lattice search (issue 6).
riskplan_add_test(optimizer_lattice_tests
  SOURCES
    primitive_library_test.cpp
    lattice_test.cpp
    edge_cost_test.cpp
    lattice_heuristic_test.cpp
    lattice_planner_test.cpp
    flyable_lattice_test.cpp
  DEPS riskplan::optimizer riskplan::missions)

# Continuous refinement, risk budget and Pareto sweep (issue 6).
riskplan_add_test(optimizer_nlp_tests
  SOURCES
    risk_field_test.cpp
    trajectory_problem_test.cpp
    nlp_solver_test.cpp
    nlopt_solver_test.cpp
    ipopt_solver_test.cpp
    nlp_known_optimum_test.cpp
    plan_pipeline_test.cpp
  DEPS riskplan::optimizer riskplan::missions)
