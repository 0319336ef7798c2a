# tools: the mission-planner command line and the benchmark programs.
add_subdirectory(plot)
add_subdirectory(exchange)
add_subdirectory(mission-planner)
if(RISKPLAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
  add_subdirectory(studies)
endif()
