# The Python module `heli` (docs/python.md): the package heli/ (Python) around the extension
# heli._heli (pybind11 bindings of the libraries, bindings/).  Built into build/python/heli,
# importable from the build tree with PYTHONPATH=build/python; `cmake --install` puts it
# where the Python it was built for looks for packages (HELI_PYTHON_INSTALL_DIR, relative to
# the prefix: Debian's dist-packages of /usr or /usr/local).
pybind11_add_module(heli_python MODULE
  bindings/campaign_bindings.cc
  bindings/conversions.cc
  bindings/identification_bindings.cc
  bindings/model_bindings.cc
  bindings/module.cc
  bindings/simulation_bindings.cc)
target_link_libraries(heli_python PRIVATE heli_runtime heli_campaign heli_identification nlohmann_json::nlohmann_json)
heli_warnings(heli_python)
set(HELI_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/heli)
set_target_properties(heli_python PROPERTIES OUTPUT_NAME _heli LIBRARY_OUTPUT_DIRECTORY ${HELI_PYTHON_PACKAGE_DIR})
target_compile_definitions(heli_python PRIVATE HELI_VERSION="${PROJECT_VERSION}")

# The package's Python files, copied beside the extension (CMake copies them again when
# they change).
set(HELI_PYTHON_FILES __init__.py _tables.py _identification.py _simulation.py)
foreach(file ${HELI_PYTHON_FILES})
  configure_file(heli/${file} ${HELI_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

set(HELI_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages CACHE STRING
  "Where cmake --install puts the Python package heli, relative to the prefix")
install(TARGETS heli_python LIBRARY DESTINATION ${HELI_PYTHON_INSTALL_DIR}/heli)
list(TRANSFORM HELI_PYTHON_FILES PREPEND ${HELI_PYTHON_PACKAGE_DIR}/ OUTPUT_VARIABLE installed_files)
install(FILES ${installed_files} DESTINATION ${HELI_PYTHON_INSTALL_DIR}/heli)

# The tests (python/tests, pytest) and the examples (examples/), run by CTest with Debian's
# Python against build/bin/heli: the module's results must be the command line's.  Without
# pytest or numpy they are registered as skipped, with the reason.
if(HELI_BUILD_TESTS)
  execute_process(COMMAND ${HELI_PYTHON} -c "import numpy, pytest" RESULT_VARIABLE heli_python_test_modules_missing
                  OUTPUT_QUIET ERROR_QUIET)
  set(HELI_PYTHON_TEST_ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1" "HELI_CLI=$<TARGET_FILE:heli>"
      "HELI_DATA_DIR=${PROJECT_SOURCE_DIR}" "HELI_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data" "MPLBACKEND=Agg")
  foreach(part model simulation identification campaign)
    if(heli_python_test_modules_missing)
      heli_skipped_test(python_${part} "python_${part} skipped: ${HELI_PYTHON} lacks numpy or pytest (apt-get install python3-numpy python3-pytest)")
      continue()
    endif()
    add_test(NAME python_${part}
             COMMAND ${HELI_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${part}.py)
    set_tests_properties(python_${part} PROPERTIES ENVIRONMENT "${HELI_PYTHON_TEST_ENVIRONMENT}" TIMEOUT 300
                         LABELS python)
  endforeach()
  # The examples, shortened (durations, samples) so that each runs in seconds, and the
  # README's five lines; each in its own temporary directory.
  set(example_arguments_derivative_sources 20)  # duration [s]
  set(example_arguments_monte_carlo 6 20)  # samples, duration [s]
  foreach(example fly_simulation_1 derivative_sources frequency_sweep monte_carlo linear_modes)
    add_test(NAME python_example_${example}
             COMMAND ${HELI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_example.py
                     ${PROJECT_SOURCE_DIR}/examples/${example}.py ${example_arguments_${example}})
    set_tests_properties(python_example_${example} PROPERTIES ENVIRONMENT "${HELI_PYTHON_TEST_ENVIRONMENT}"
                         TIMEOUT 300 LABELS python)
  endforeach()
  add_test(NAME python_readme_example
           COMMAND ${HELI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_example.py --readme ${PROJECT_SOURCE_DIR}/README.md)
  set_tests_properties(python_readme_example PROPERTIES ENVIRONMENT "${HELI_PYTHON_TEST_ENVIRONMENT}" TIMEOUT 300
                       LABELS python)
endif()
