# plot: the figures of the tools, drawn with Cairo (antialiased, DejaVu Sans) to PNG, SVG or PDF:
# maps with colour bars, line and bar charts. Used by `mission-planner evaluate --png`, map,
# study, plan and report. Tools only: the algorithm modules never write files.
riskplan_add_module(plot
  SOURCES
    src/png_writer.cpp
    src/map_plot.cpp
    src/canvas.cpp
    src/figure.cpp
    src/chart.cpp
    src/chart_support.cpp
  PUBLIC_DEPS riskplan::core
  PRIVATE_DEPS PkgConfig::CAIRO)
