# plot: small raster plotting for the tools (PNG via libpng): map views, filled polygons,
# polylines and colour maps. Used by `mission-planner evaluate --png`; the issue 7 plotting
# module grows from it. Tools only: the algorithm modules never write files.
riskplan_add_module(plot
  SOURCES
    src/png_writer.cpp
    src/map_plot.cpp
    src/figure.cpp
    src/font.cpp
    src/draw.cpp
  PUBLIC_DEPS riskplan::core
  PRIVATE_DEPS PNG::PNG)
