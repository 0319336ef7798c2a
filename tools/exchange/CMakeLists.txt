# exchange: exports of trajectories for ground stations and GIS tools (GeoJSON, KML, CSV,
# QGroundControl .plan, QGC WPL 110) and importers of waypoint routes. Tools only: it writes the
# files the algorithm modules never write.
riskplan_add_module(exchange
  SOURCES
    src/track_export.cpp
    src/geofence.cpp
    src/geojson.cpp
    src/kml.cpp
    src/csv.cpp
    src/qgc_plan.cpp
    src/qgc_wpl.cpp
    src/route_import.cpp
    src/route_geometry.cpp
  PUBLIC_DEPS riskplan::missions riskplan::risk riskplan::primitives riskplan::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json riskplan_geographiclib GDAL::GDAL)
