# Helpers that give every module and test the same warnings, sanitizers and layout.

set(RISKPLAN_WARNINGS -Wall -Wextra -Wpedantic)
if(RISKPLAN_WERROR)
  list(APPEND RISKPLAN_WARNINGS -Werror)
endif()

add_library(riskplan_build_flags INTERFACE)
target_compile_options(riskplan_build_flags INTERFACE ${RISKPLAN_WARNINGS})
if(RISKPLAN_SANITIZE)
  target_compile_options(riskplan_build_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(riskplan_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# riskplan_add_module(NAME SOURCES a.cpp ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# Creates target riskplan_<NAME> with alias riskplan::<NAME>; public headers live in
# <NAME>/include/riskplan/<NAME>/.
function(riskplan_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(riskplan_${name} ${ARG_SOURCES})
  add_library(riskplan::${name} ALIAS riskplan_${name})
  target_include_directories(riskplan_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(riskplan_${name} PUBLIC ${ARG_PUBLIC_DEPS}
    PRIVATE riskplan_build_flags ${ARG_PRIVATE_DEPS})
  set_target_properties(riskplan_${name} PROPERTIES EXPORT_NAME ${name}
    POSITION_INDEPENDENT_CODE ON)
endfunction()

# riskplan_add_test(NAME SOURCES ... DEPS ...): one GoogleTest executable, tests discovered by CTest.
function(riskplan_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE riskplan_build_flags riskplan_test_support ${ARG_DEPS}
    GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "RISKPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
