# benchmark programs

# DLA and SIF corridor evaluators (issue 4): a timed program, medians of repeated runs.
add_executable(corridor_bench corridor_bench.cpp)
target_link_libraries(corridor_bench PRIVATE riskplan_build_flags riskplan::risk)

# Descent models and impact kernels (issue 3): timed programs, medians of repeated runs.
add_executable(descent_bench descent_bench.cpp)
target_link_libraries(descent_bench PRIVATE riskplan_build_flags riskplan::risk)
add_executable(kernel_bench kernel_bench.cpp)
target_link_libraries(kernel_bench PRIVATE riskplan_build_flags riskplan::risk)

# Path POF of 004 and its time/quality study (issue 5).
add_executable(pof_bench pof_bench.cpp)
target_link_libraries(pof_bench PRIVATE riskplan_build_flags riskplan::risk riskplan::missions)
add_executable(time_quality_study time_quality_study.cpp)
target_link_libraries(time_quality_study PRIVATE riskplan_build_flags riskplan::risk riskplan::missions)

# Risk map of 001, FFT against the direct per-cell sum (issue 5).
add_executable(map_bench map_bench.cpp)
target_link_libraries(map_bench PRIVATE riskplan_build_flags riskplan::risk riskplan::missions)

# Lattice planner and NLP refinement (issue 6).
add_executable(lattice_bench lattice_bench.cpp)
target_link_libraries(lattice_bench PRIVATE riskplan_build_flags riskplan::optimizer riskplan::missions)
add_executable(nlp_bench nlp_bench.cpp)
target_link_libraries(nlp_bench PRIVATE riskplan_build_flags riskplan::optimizer riskplan::missions)

# End-to-end planning of the examples, NLP derivatives exact against central differences
# (issue 14).
add_executable(plan_bench plan_bench.cpp)
target_link_libraries(plan_bench PRIVATE riskplan_build_flags riskplan::api)

# Risk-budget runs of the city crossing (issue 14: under 5 s).
add_executable(budget_bench budget_bench.cpp)
target_link_libraries(budget_bench PRIVATE riskplan_build_flags riskplan::api)

# Re-planning from the midpoint of the city crossing after a new no-fly square (issue 14 part 5).
add_executable(replan_bench replan_bench.cpp)
target_link_libraries(replan_bench PRIVATE riskplan_build_flags riskplan::api)

# Batched ballistic descent against the scalar model (issue 16); tools/bench/python_descent_bench.py
# adds the Python call and CasEx when it is importable.
add_executable(ballistic_batch_bench ballistic_batch_bench.cpp)
target_link_libraries(ballistic_batch_bench PRIVATE riskplan_build_flags riskplan::risk)

# Tiled risk maps of whole regions (issue 17): a synthetic regional population GeoTIFF and the
# tiled map over it (tools/bench/region_bench.sh runs both).
add_executable(make_region_population make_region_population.cpp)
target_link_libraries(make_region_population PRIVATE riskplan_build_flags riskplan::core)
add_executable(region_bench region_bench.cpp)
target_link_libraries(region_bench PRIVATE riskplan_build_flags riskplan::risk riskplan::missions)
