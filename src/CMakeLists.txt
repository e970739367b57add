configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/generated/auvplan/version.hpp @ONLY)

add_library(auvplan_core STATIC
  field/field_factory.cpp
  field/netcdf_field.cpp
  field/netcdf_reader.cpp
  field/netcdf_memory.cpp
  field/netcdf/schema.cpp
  field/netcdf/util.cpp
  field/netcdf/velocity.cpp
  field/netcdf/roms_cgrid.cpp
  field/netcdf/cf_lonlat.cpp
  field/netcdf/projected_xy.cpp
  field/netcdf/time_axis.cpp
  field/netcdf/cf_zlevels.cpp
  field/netcdf/roms_slevels.cpp
  field/netcdf/grid_fields.cpp
  field/netcdf_header_check.cpp
  field/roms_vertical.cpp
  field/forecast_paths.cpp
  profiles/dive_profiles.cpp
  traverse/edge_traverser.cpp
  grid/grid.cpp
  bounds/graph_bounds.cpp
  search/time_dependent_search.cpp
  scenarios/robust_refiner.cpp
  scenarios/robust_search.cpp
  scenarios/scenario_executor.cpp
  scenarios/scenario_planner.cpp
  refine/band_changes.cpp
  refine/rest_of_route.cpp
  refine/route_refiner.cpp
  core/planner.cpp
  parallel/chunked_executor.cpp
  parallel/local_executors.cpp
  io/xml_attributes.cpp
  io/mission_xml.cpp
  io/result_io.cpp
  io/geo_frame.cpp
  io/route_export.cpp
  io/slocum_format.cpp
  io/slocum_mission.cpp
  io/guidance_json.cpp
  io/route_reader.cpp
  io/safe_input.cpp
  io/safe_output.cpp
  cli/option_values.cpp
  io/route_formats.cpp
  io/export_naming.cpp
  times/time_syntax.cpp
  diagnose/no_route.cpp
  progress/progress.cpp
  guidance/guided_flight.cpp
  guidance/mission_guidance.cpp
  guidance/flyable_list.cpp
  run/evaluate_run.cpp
  run/guided_plan.cpp
  run/plan_run.cpp
  io/forecast_description.cpp
)
add_library(auvplan::core ALIAS auvplan_core)
target_include_directories(auvplan_core
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}
    ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(auvplan_core
  PUBLIC Threads::Threads
  PRIVATE TBB::tbb netCDF::netcdf ${GeographicLib_LIBRARIES} $<BUILD_INTERFACE:auvplan_warnings> pugixml::pugixml
          nlohmann_json::nlohmann_json)
target_compile_features(auvplan_core PUBLIC cxx_std_20)

# The MPI executor is a library of its own, so only programs that run under
# mpirun link Open MPI.
if(AUVPLAN_WITH_MPI)
  add_library(auvplan_mpi STATIC parallel/mpi_executor.cpp)
  add_library(auvplan::mpi ALIAS auvplan_mpi)
  target_include_directories(auvplan_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(auvplan_mpi PUBLIC auvplan_core MPI::MPI_CXX PRIVATE TBB::tbb auvplan_warnings)
  target_compile_definitions(auvplan_mpi PUBLIC AUVPLAN_HAVE_MPI=1)
endif()
