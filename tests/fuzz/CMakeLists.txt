# libFuzzer targets of the readers of untrusted files (tests/fuzz/README.md). With RISKPLAN_FUZZ
# (clang) each becomes a fuzzer fuzz_<target>; in the ordinary build each becomes a replay program
# that CTest runs over its seed corpus and its regression corpus (every input that ever crashed).

set(RISKPLAN_FUZZ_TARGETS
  mission_yaml=riskplan::missions
  asc_raster=riskplan::core
  csv_raster=riskplan::core
  geotiff_raster=riskplan::core
  geojson_vector=riskplan::core
  kml_vector=riskplan::core
  shapefile_vector=riskplan::core
  plan_route=riskplan::exchange
  wpl_route=riskplan::exchange
  geojson_route=riskplan::exchange)

set(fuzz_programs "")
foreach(entry IN LISTS RISKPLAN_FUZZ_TARGETS)
  string(REPLACE "=" ";" parts "${entry}")
  list(GET parts 0 target)
  list(GET parts 1 library)
  if(RISKPLAN_FUZZ)
    set(program fuzz_${target})
    add_executable(${program} ${target}_fuzz.cpp)
    target_link_options(${program} PRIVATE -fsanitize=fuzzer)
  else()
    set(program fuzz_replay_${target})
    add_executable(${program} ${target}_fuzz.cpp replay_main.cpp)
    add_test(NAME fuzz_replay_${target}
      COMMAND ${program} ${CMAKE_CURRENT_SOURCE_DIR}/${target}
              ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  endif()
  target_link_libraries(${program} PRIVATE riskplan_build_flags ${library} GDAL::GDAL)
  target_compile_definitions(${program} PRIVATE
    RISKPLAN_FUZZ_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/missions/examples")
  list(APPEND fuzz_programs ${program})
endforeach()
add_custom_target(fuzz_all DEPENDS ${fuzz_programs})
