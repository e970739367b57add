add_executable(auvplan auvplan.cpp)
target_link_libraries(auvplan PRIVATE auvplan::core auvplan_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
# `auvplan field` describes forecast files through the field module's reader.
target_include_directories(auvplan PRIVATE ${PROJECT_SOURCE_DIR}/src)
if(AUVPLAN_WITH_MPI)
  target_link_libraries(auvplan PRIVATE auvplan::mpi)
endif()
