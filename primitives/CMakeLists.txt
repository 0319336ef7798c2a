# primitives: the Avanzini motion primitive, trajectories and feasibility limits. Uses core.
riskplan_add_module(primitives
  SOURCES
    src/primitive.cpp
    src/trajectory.cpp
    src/feasibility.cpp
  PUBLIC_DEPS riskplan::core)
