# Tests of the high-level API (api/): evaluation by method name, thread safety, missions built
# in code.
riskplan_add_test(api_tests
  SOURCES
    evaluate_test.cpp
    mission_builder_test.cpp
    plan_test.cpp
    replan_test.cpp
    study_test.cpp
  DEPS riskplan::api)
