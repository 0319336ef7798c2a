riskplan_add_test(risk_tests
  SOURCES
    ode_test.cpp
    descent_test.cpp
    ballistic_test.cpp
    uncertainty_test.cpp
    quadrature_test.cpp
    wind_model_test.cpp
    flyaway_test.cpp
    impact_kernel_test.cpp
    lethal_area_test.cpp
    fatality_test.cpp
    impact_probability_test.cpp
    descent_api_test.cpp
  DEPS riskplan::risk)

# DLA and SIF corridor evaluators (issue 4); the coastal example needs the missions module.
riskplan_add_test(risk_corridor_tests
  SOURCES
    corridor_geometry_test.cpp
    dla_corridor_test.cpp
    sif_corridor_test.cpp
    sif_table_test.cpp
  DEPS riskplan::risk riskplan::missions)
