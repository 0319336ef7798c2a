# optimizer: minimising risk. A lattice of feasible primitives searched with A* (Boost.Graph) and
# continuous refinement of the primitives (NLopt, Ipopt behind one solver interface). Uses
# core, primitives and risk; reads and writes no files.
riskplan_add_module(optimizer
  SOURCES
    # lattice search (issue 6)
    src/primitive_library.cpp
    src/lattice.cpp
    src/edge_cost.cpp
    src/lattice_heuristic.cpp
    src/lattice_planner.cpp
    # continuous refinement, risk budget and Pareto sweep (issue 6)
    src/flight_limits.cpp
    src/flight_margins.cpp
    src/risk_field.cpp
    src/trajectory_problem.cpp
    src/nlp_solver.cpp
    src/nlopt_solver.cpp
    src/ipopt_solver.cpp
    src/plan_pipeline.cpp
  PUBLIC_DEPS riskplan::risk riskplan::primitives riskplan::core
  PRIVATE_DEPS Boost::headers NLopt::nlopt PkgConfig::IPOPT)
