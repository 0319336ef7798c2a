riskplan_add_test(risk_tests
  SOURCES
    ode_test.cpp
    descent_test.cpp
    ballistic_test.cpp
    ballistic_batch_test.cpp
    uncertainty_test.cpp
    quadrature_test.cpp
    wind_model_test.cpp
    flyaway_test.cpp
    impact_kernel_test.cpp
    lethal_area_test.cpp
    fatality_test.cpp
    impact_probability_test.cpp
    descent_api_test.cpp
    sora_test.cpp
  DEPS riskplan::risk)

# DLA and SIF corridor evaluators (issue 4); the coastal example needs the missions module.
riskplan_add_test(risk_corridor_tests
  SOURCES
    corridor_geometry_test.cpp
    dla_corridor_test.cpp
    sif_corridor_test.cpp
    sif_table_test.cpp
  DEPS riskplan::risk riskplan::missions)

# Path POF of 004 (issue 5); the Kolding-Aalborg example needs the missions module.
riskplan_add_test(risk_pof_tests
  SOURCES
    path_pof_test.cpp
  DEPS riskplan::risk riskplan::missions)

# Risk maps of 001 (issue 5); the city example needs the missions module.
riskplan_add_test(risk_map_tests
  SOURCES
    fft_convolution_test.cpp
    risk_map_test.cpp
    map_evaluator_test.cpp
  DEPS riskplan::risk riskplan::missions)
