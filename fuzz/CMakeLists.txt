# libFuzzer targets (clang only; the `fuzz` preset). Each links the library built
# with the same sanitizers; scripts/fuzz.sh runs them on the corpus in corpus/.
set(AUVPLAN_FUZZ_TARGETS
  fuzz_mission
  fuzz_route_csv
  fuzz_route_geojson
  fuzz_route_goto
  fuzz_route_result_xml
  fuzz_netcdf_header
  fuzz_options
)
foreach(name IN LISTS AUVPLAN_FUZZ_TARGETS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE auvplan::core)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
