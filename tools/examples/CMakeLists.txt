# Example programs that use riskplan as an installed package, the way ground-station software
# does. Build against an install prefix:
#   cmake --install build --prefix /opt/riskplan
#   cmake -S tools/examples -B build-examples -DCMAKE_PREFIX_PATH=/opt/riskplan
#   cmake --build build-examples
#   build-examples/ground_station missions/examples/coastal_town.yaml
cmake_minimum_required(VERSION 3.22)
project(riskplan_examples LANGUAGES CXX)

find_package(riskplan 0.1 REQUIRED)

add_executable(ground_station ground_station.cpp)
target_link_libraries(ground_station PRIVATE riskplan::riskplan)
