# Tests of the exchange library: exports parsed back (with nlohmann-json and, as a GIS tool
# would, GDAL/OGR) and the route importers.
riskplan_add_test(exchange_tests
  SOURCES
    track_export_test.cpp
    geofence_test.cpp
    geojson_test.cpp
    kml_test.cpp
    csv_test.cpp
    qgc_plan_test.cpp
    qgc_wpl_test.cpp
    route_import_test.cpp
    route_geometry_test.cpp
  DEPS riskplan::exchange nlohmann_json::nlohmann_json GDAL::GDAL riskplan_geographiclib)
