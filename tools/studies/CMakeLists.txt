# Paper studies (issue 7): programs that reproduce the documents' parameter figures. The
# risk-against-altitude studies are mission-planner study commands (run_studies.sh).

# 000 Figs 7-8: SIF length and width against Pi for several navigation errors.
add_executable(sif_size_study sif_size_study.cpp)
target_link_libraries(sif_size_study PRIVATE riskplan_build_flags riskplan::risk riskplan::plot)
