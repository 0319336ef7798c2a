riskplan_add_test(risk_tests
  SOURCES
    descent/ode_test.cpp
    descent/descent_test.cpp
    descent/ballistic_test.cpp
    descent/ballistic_batch_test.cpp
    descent/uncertainty_test.cpp
    descent/quadrature_test.cpp
    descent/wind_model_test.cpp
    descent/flyaway_test.cpp
    harm/impact_kernel_test.cpp
    harm/lethal_area_test.cpp
    harm/fatality_test.cpp
    harm/impact_probability_test.cpp
    descent/descent_api_test.cpp
    evaluators/sora_test.cpp
  DEPS riskplan::risk)

# DLA and SIF corridor evaluators (issue 4); the coastal example needs the missions module.
riskplan_add_test(risk_corridor_tests
  SOURCES
    evaluators/corridor_geometry_test.cpp
    evaluators/dla_corridor_test.cpp
    evaluators/sif_corridor_test.cpp
    evaluators/sif_table_test.cpp
  DEPS riskplan::risk riskplan::missions)

# Path POF of 004 (issue 5); the Kolding-Aalborg example needs the missions module.
riskplan_add_test(risk_pof_tests
  SOURCES
    evaluators/path_pof_test.cpp
  DEPS riskplan::risk riskplan::missions)

# Risk maps of 001 (issue 5); the city example needs the missions module.
riskplan_add_test(risk_map_tests
  SOURCES
    harm/fft_convolution_test.cpp
    evaluators/risk_map_test.cpp
    evaluators/map_evaluator_test.cpp
  DEPS riskplan::risk riskplan::missions)
