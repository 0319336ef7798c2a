# risk: descent models (parabolic, ballistic with drag, glide, parachute, flyaway), impact
# kernels with wind, exposed-area and fatality models. Uses core only.
# Three inner layers, each using only those before it (folders of include/riskplan/risk, src and
# tests/risk):
#   descent/     what happens after a failure: descent models, wind, uncertain failure states
#   harm/        where it lands and whom it harms: impact kernels, lethal area, fatality, FFT
#   evaluators/  risk of a trajectory or an area: DLA/SIF corridors, path POF, risk map, SORA
riskplan_add_module(risk
  SOURCES
    src/descent/ode.cpp
    src/descent/descent.cpp
    src/descent/ballistic.cpp
    src/descent/ballistic_batch.cpp
    src/descent/quadrature.cpp
    src/descent/wind_model.cpp
    src/descent/uncertainty.cpp
    src/descent/flyaway.cpp
    src/harm/impact_kernel.cpp
    src/harm/lethal_area.cpp
    src/harm/fatality.cpp
    src/harm/impact_probability.cpp
    src/descent/descent_api.cpp
    src/evaluators/sora.cpp
    src/evaluators/evaluator.cpp
  PUBLIC_DEPS riskplan::core)

# DLA and SIF corridor evaluators of 000 (issue 4). The evaluator interface uses primitives.
target_sources(riskplan_risk PRIVATE
  src/evaluators/corridor_geometry.cpp
  src/evaluators/dla_corridor.cpp
  src/evaluators/sif_corridor.cpp
  src/evaluators/sif_table.cpp)
target_link_libraries(riskplan_risk PUBLIC riskplan::primitives)

# Path POF of 004 (issue 5).
target_sources(riskplan_risk PRIVATE
  src/evaluators/path_pof.cpp)

# Risk maps of 001 by FFT convolution, and the evaluator that integrates a map along a track
# (issue 5).
target_sources(riskplan_risk PRIVATE
  src/harm/fft_convolution.cpp
  src/evaluators/risk_map.cpp
  src/evaluators/map_evaluator.cpp)
target_link_libraries(riskplan_risk PRIVATE PkgConfig::FFTW3)

# The batched ballistic descent vectorises only without errno from sqrt and with speculated
# arithmetic on unused lanes; neither changes a result (the tests compare bit for bit with the
# scalar model).
set_source_files_properties(src/descent/ballistic_batch.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
