# cmake --install: the auvplan binary, its man page and bash completion, the
# public headers and the CMake package (find_package(auvplan), target
# auvplan::core). The MPI executor library is not installed.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS auvplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(auvplan_core PROPERTIES EXPORT_NAME core)  # auvplan::core, as in the build
install(TARGETS auvplan_core EXPORT auvplanTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/auvplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/auvplan/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/auvplan)
install(FILES ${PROJECT_SOURCE_DIR}/docs/auvplan.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_SOURCE_DIR}/tools/auvplan-completion.bash
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME auvplan)

set(AUVPLAN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/auvplan)
install(EXPORT auvplanTargets NAMESPACE auvplan:: DESTINATION ${AUVPLAN_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/auvplanConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/auvplanConfig.cmake INSTALL_DESTINATION ${AUVPLAN_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/auvplanConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/auvplanConfig.cmake ${PROJECT_BINARY_DIR}/auvplanConfigVersion.cmake
        DESTINATION ${AUVPLAN_CMAKE_DIR})
