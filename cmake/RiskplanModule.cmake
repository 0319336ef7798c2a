# Helpers that give every module and test the same warnings, sanitizers and layout, and the
# install rules of the CMake package `riskplan` (find_package(riskplan), riskplan::riskplan).

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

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
if(RISKPLAN_FUZZ)
  # Coverage for libFuzzer in every library; the targets link the fuzzer itself (tests/fuzz).
  target_compile_options(riskplan_build_flags INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
  target_link_options(riskplan_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# riskplan_add_module(NAME SOURCES a.cpp ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# Creates target riskplan_<NAME> with alias riskplan::<NAME>; public headers live in
# <NAME>/include/riskplan/<NAME>/. The library and its headers are installed and exported as
# riskplan::<NAME>; the warning flags stay in the build tree.
function(riskplan_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(riskplan_${name} ${ARG_SOURCES})
  add_library(riskplan::${name} ALIAS riskplan_${name})
  target_include_directories(riskplan_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(riskplan_${name} PUBLIC ${ARG_PUBLIC_DEPS}
    PRIVATE $<BUILD_INTERFACE:riskplan_build_flags> ${ARG_PRIVATE_DEPS})
  target_compile_features(riskplan_${name} PUBLIC cxx_std_20)
  set_target_properties(riskplan_${name} PROPERTIES EXPORT_NAME ${name}
    POSITION_INDEPENDENT_CODE ON)
  install(TARGETS riskplan_${name} EXPORT riskplanTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY RISKPLAN_MODULES riskplan_${name})
endfunction()

# Static libraries carry their private dependencies as link-only entries of the export, so the
# one non-imported helper target among them is exported too; the package config finds the
# imported ones again (cmake/riskplanConfig.cmake.in).
if(TARGET riskplan_geographiclib)
  install(TARGETS riskplan_geographiclib EXPORT riskplanTargets)
endif()

# riskplan_install_package(): riskplan::riskplan (an interface target linking every module), the
# export set and the package config and version files under <libdir>/cmake/riskplan. Call once,
# after every module has been added.
function(riskplan_install_package)
  get_property(modules GLOBAL PROPERTY RISKPLAN_MODULES)
  add_library(riskplan_all INTERFACE)
  add_library(riskplan::riskplan ALIAS riskplan_all)
  target_link_libraries(riskplan_all INTERFACE ${modules})
  set_target_properties(riskplan_all PROPERTIES EXPORT_NAME riskplan)
  install(TARGETS riskplan_all EXPORT riskplanTargets)
  set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/riskplan)
  install(EXPORT riskplanTargets NAMESPACE riskplan:: DESTINATION ${config_dir})
  # Whether GeographicLib was found through pkg-config (the config must then do the same).
  if(TARGET PkgConfig::GEOGRAPHICLIB)
    set(RISKPLAN_GEOGRAPHICLIB_PKGCONFIG ON)
  else()
    set(RISKPLAN_GEOGRAPHICLIB_PKGCONFIG OFF)
  endif()
  configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/riskplanConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/riskplanConfig.cmake"
    INSTALL_DESTINATION ${config_dir})
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/riskplanConfigVersion.cmake"
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/riskplanConfig.cmake"
    "${PROJECT_BINARY_DIR}/riskplanConfigVersion.cmake" DESTINATION ${config_dir})
endfunction()

# riskplan_add_test(NAME SOURCES ... DEPS ...): one GoogleTest executable, tests discovered by CTest.
function(riskplan_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE riskplan_build_flags riskplan_test_support ${ARG_DEPS}
    GTest::gtest GTest::gtest_main)
  # A GTEST_SKIP (e.g. the browser test without chromium) shows as skipped in CTest.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "RISKPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endfunction()
