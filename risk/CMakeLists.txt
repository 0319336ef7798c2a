# risk: descent models (parabolic, ballistic with drag, glide, parachute, flyaway), impact
# kernels with wind, exposed-area and fatality models. Uses core only.
riskplan_add_module(risk
  SOURCES
    src/ode.cpp
    src/descent.cpp
    src/ballistic.cpp
    src/ballistic_batch.cpp
    src/quadrature.cpp
    src/wind_model.cpp
    src/uncertainty.cpp
    src/flyaway.cpp
    src/impact_kernel.cpp
    src/lethal_area.cpp
    src/fatality.cpp
    src/impact_probability.cpp
    src/descent_api.cpp
    src/sora.cpp
    src/evaluator.cpp
  PUBLIC_DEPS riskplan::core)

# DLA and SIF corridor evaluators of 000 (issue 4). The evaluator interface uses primitives.
target_sources(riskplan_risk PRIVATE
  src/corridor_geometry.cpp
  src/dla_corridor.cpp
  src/sif_corridor.cpp
  src/sif_table.cpp)
target_link_libraries(riskplan_risk PUBLIC riskplan::primitives)

# Path POF of 004 (issue 5).
target_sources(riskplan_risk PRIVATE
  src/path_pof.cpp)

# Risk maps of 001 by FFT convolution, and the evaluator that integrates a map along a track
# (issue 5).
target_sources(riskplan_risk PRIVATE
  src/fft_convolution.cpp
  src/risk_map.cpp
  src/map_evaluator.cpp)
target_link_libraries(riskplan_risk PRIVATE PkgConfig::FFTW3)

# The batched ballistic descent vectorises only without errno from sqrt and with speculated
# arithmetic on unused lanes; neither changes a result (the tests compare bit for bit with the
# scalar model).
set_source_files_properties(src/ballistic_batch.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
