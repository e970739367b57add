find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per module, plus scenario tests. Random tests take their seed
# from AUVPLAN_TEST_SEED (default in test_support.hpp).
set(AUVPLAN_TEST_SOURCES
  test_field.cpp
  test_profiles.cpp
  test_traverse.cpp
  test_grid.cpp
  test_search.cpp
  test_zermelo.cpp
  test_paper_mission.cpp
  test_mission_io.cpp
  test_cli.cpp
  test_parallel.cpp
  test_netcdf.cpp
  test_netcdf_schema.cpp
  test_export.cpp
  test_forecast_planning.cpp
  test_route_tools.cpp
  test_geo_frame.cpp
  test_hostile.cpp
  test_times.cpp
  test_diagnose.cpp
  test_scenarios.cpp
  test_refine.cpp
  test_regression.cpp
  test_bounds.cpp
  test_guidance.cpp
  test_netcdf_memory.cpp
)
if(AUVPLAN_WITH_MPI)
  list(APPEND AUVPLAN_TEST_SOURCES test_mpi.cpp)
endif()
foreach(source IN LISTS AUVPLAN_TEST_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE auvplan::core auvplan_warnings GTest::gtest GTest::gtest_main netCDF::netcdf)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    AUVPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AUVPLAN_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data"
    AUVPLAN_CLI_PATH="$<TARGET_FILE:auvplan>")
  if(name STREQUAL "test_mpi")
    # Each case starts up to 4 ranks on a 2-core machine: run them alone.
    # The refinement costs one leg at a time through the MPI executor, a round
    # trip each: with ranks oversubscribed a case takes minutes, so 15 min.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE LABELS mpi TIMEOUT 900)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endforeach()
add_dependencies(test_cli auvplan)
add_dependencies(test_forecast_planning auvplan)
add_dependencies(test_route_tools auvplan)
add_dependencies(test_netcdf_schema auvplan)
add_dependencies(test_hostile auvplan)
add_dependencies(test_scenarios auvplan)
add_dependencies(test_guidance auvplan)
if(AUVPLAN_WITH_MPI)
  add_dependencies(test_mpi auvplan)
endif()

# cmake --install into a temporary prefix and a program built against it.
add_test(NAME install.find_package
         COMMAND ${CMAKE_COMMAND} -D BUILD_DIR=${PROJECT_BINARY_DIR} -D SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -D WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install.find_package PROPERTIES TIMEOUT 300)
