# benchmark programs

# DLA and SIF corridor evaluators (issue 4): a timed program, medians of repeated runs.
add_executable(corridor_bench corridor_bench.cpp)
target_link_libraries(corridor_bench PRIVATE riskplan_build_flags riskplan::risk)

# Descent models and impact kernels (issue 3): timed programs, medians of repeated runs.
add_executable(descent_bench descent_bench.cpp)
target_link_libraries(descent_bench PRIVATE riskplan_build_flags riskplan::risk)
add_executable(kernel_bench kernel_bench.cpp)
target_link_libraries(kernel_bench PRIVATE riskplan_build_flags riskplan::risk)
