# missions: the YAML mission format and the vehicle catalogue. Uses core and primitives.

# The vehicle catalogue is compiled into the library (a raw string literal in a generated source)
# so that installed programs need no source tree. Editing vehicles.yaml re-runs the configure step.
set(RISKPLAN_VEHICLE_CATALOGUE "${CMAKE_CURRENT_SOURCE_DIR}/data/vehicles.yaml")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${RISKPLAN_VEHICLE_CATALOGUE}")
file(READ "${RISKPLAN_VEHICLE_CATALOGUE}" RISKPLAN_VEHICLE_CATALOGUE_TEXT)
string(FIND "${RISKPLAN_VEHICLE_CATALOGUE_TEXT}" ")rp_vehicles\"" RISKPLAN_DELIMITER_AT)
if(NOT RISKPLAN_DELIMITER_AT EQUAL -1)
  message(FATAL_ERROR "${RISKPLAN_VEHICLE_CATALOGUE} contains the raw string delimiter "
                      "')rp_vehicles\"'; change the delimiter in "
                      "src/vehicle_catalogue_data.cpp.in")
endif()
configure_file(src/vehicle_catalogue_data.cpp.in
               "${CMAKE_CURRENT_BINARY_DIR}/generated/vehicle_catalogue_data.cpp" @ONLY)

riskplan_add_module(missions
  SOURCES
    src/yaml_support.cpp
    src/vehicle_yaml.cpp
    src/vehicle_catalogue.cpp
    src/mission.cpp
    src/mission_settings.cpp
    src/mission_load.cpp
    src/mission_save.cpp
    src/mission_check.cpp
    src/layer_cells.cpp
    src/layer_windows.cpp
    src/route_check.cpp
    "${CMAKE_CURRENT_BINARY_DIR}/generated/vehicle_catalogue_data.cpp"
  PUBLIC_DEPS riskplan::core riskplan::primitives
  PRIVATE_DEPS yaml-cpp)
target_include_directories(riskplan_missions PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
