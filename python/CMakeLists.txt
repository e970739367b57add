# The Python package `auvplan`: the pybind11 module _auvplan plus the pure
# Python sources, assembled as an importable package in ${CMAKE_BINARY_DIR}/python
# (PYTHONPATH=build/release/python) and installed by cmake --install.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(AUVPLAN_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
set(AUVPLAN_PYTHON_SOURCES
  auvplan/__init__.py
  auvplan/__init__.pyi
  auvplan/_dataset.py
  auvplan/_result.py
  auvplan/py.typed
)

# The static core library goes into the extension module: position-independent
# code (the core alone; the programs and tests keep their own flags).
set_target_properties(auvplan_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# NO_EXTRAS: no LTO (the core is not built with it) and no stripping.
pybind11_add_module(auvplan_python MODULE NO_EXTRAS src/auvplan_module.cpp)
set_target_properties(auvplan_python PROPERTIES
  OUTPUT_NAME _auvplan
  LIBRARY_OUTPUT_DIRECTORY ${AUVPLAN_PYTHON_DIR}/auvplan)
target_link_libraries(auvplan_python PRIVATE auvplan::core auvplan_warnings)

# The pure Python files beside the module, copied whenever they change.
set(_copied)
foreach(source IN LISTS AUVPLAN_PYTHON_SOURCES)
  set(out ${AUVPLAN_PYTHON_DIR}/${source})
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${source} ${out}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  list(APPEND _copied ${out})
endforeach()
add_custom_target(auvplan_python_sources ALL DEPENDS ${_copied})
add_dependencies(auvplan_python auvplan_python_sources)

# cmake --install: into the interpreter's site-packages under the prefix
# (lib/python3.X/site-packages; Debian's own interpreter also reads
# /usr/local/lib/python3.X/dist-packages, so AUVPLAN_PYTHON_INSTALL_DIR may name it).
set(AUVPLAN_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the auvplan Python package (relative: under the prefix)")
install(TARGETS auvplan_python LIBRARY DESTINATION ${AUVPLAN_PYTHON_INSTALL_DIR}/auvplan)
foreach(source IN LISTS AUVPLAN_PYTHON_SOURCES)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/${source} DESTINATION ${AUVPLAN_PYTHON_INSTALL_DIR}/auvplan)
endforeach()

if(AUVPLAN_BUILD_TESTS)
  # pytest (Debian's python3-pytest) on the built package; the CLI is the reference.
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  add_test(NAME install.python
           COMMAND ${CMAKE_COMMAND} -D BUILD_DIR=${PROJECT_BINARY_DIR} -D WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
                   -D PYTHON=${Python3_EXECUTABLE} -D PACKAGE_DIR=${AUVPLAN_PYTHON_INSTALL_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(install.python PROPERTIES TIMEOUT 300)
  set_tests_properties(python_tests PROPERTIES
    TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${AUVPLAN_PYTHON_DIR};AUVPLAN_CLI=$<TARGET_FILE:auvplan>;AUVPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
endif()
