# api: the high-level library interface for ground stations (load or build a mission, evaluate
# by method name, per-primitive risk, plan). Uses missions, optimizer, risk, primitives, core.
riskplan_add_module(api
  SOURCES
    src/mission_builder.cpp
    src/evaluate.cpp
    src/evaluator_settings.cpp
    src/plan.cpp
    src/replan.cpp
    src/study.cpp
  PUBLIC_DEPS riskplan::missions riskplan::optimizer riskplan::risk riskplan::primitives
    riskplan::core)
