# The Python module `cablelash` (CABLELASH_PYTHON=ON): nanobind over the same lib/ targets
# and the command's subcommands (apps/, cablelash_cli), in this build. The package lands in
# ${PROJECT_BINARY_DIR}/python/cablelash (PYTHONPATH=build/python), and `pip install .`
# (pyproject.toml, scikit-build-core) installs it from the component "python".
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_VARIABLE _nanobind_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _nanobind_rc)
if(NOT _nanobind_rc EQUAL 0)
  message(FATAL_ERROR "CABLELASH_PYTHON=ON: ${Python_EXECUTABLE} has no nanobind "
                      "(scripts/setup --python makes build/python-venv with it)")
endif()
find_package(nanobind CONFIG REQUIRED PATHS "${_nanobind_dir}" NO_DEFAULT_PATH)

set(_package_dir ${PROJECT_BINARY_DIR}/python/cablelash)
nanobind_add_module(_cablelash NB_STATIC src/module.cpp src/native_support.cpp src/compensator.cpp)
if(TARGET cablelash_figures_cli)  # plot, report and demo in-process too
  target_link_libraries(_cablelash PRIVATE cablelash_figures_cli cablelash::eval)
else()
  target_link_libraries(_cablelash PRIVATE cablelash_cli cablelash::eval)
endif()
target_compile_definitions(_cablelash PRIVATE CABLELASH_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(_cablelash PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_package_dir})

# The package's Python files beside the module, copied on every build (edits show at once).
file(GLOB _py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cablelash/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/cablelash/py.typed)  # not the .pyi: this build makes it
add_custom_target(cablelash_python_files
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_package_dir}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_py_files} ${_package_dir}/
  COMMENT "Copying the cablelash Python package to ${_package_dir}")
add_dependencies(_cablelash cablelash_python_files)

# Stubs of the native part for editors and help(): python/cablelash/_cablelash.pyi is
# committed (the wheel takes it from there: stubgen imports the package, which needs
# numpy, absent from pip's isolated build environment); this build makes them anew with
# nanobind's stubgen and tests/python checks the two are the same.
nanobind_add_stub(_cablelash_stub MODULE cablelash._cablelash
  OUTPUT ${_package_dir}/_cablelash.pyi PYTHON_PATH ${PROJECT_BINARY_DIR}/python
  DEPENDS _cablelash)

install(TARGETS _cablelash LIBRARY DESTINATION cablelash COMPONENT python)

# The pytest suite (tests/python) against this build's module and command, and the fresh
# clone's `pip install .`; both in scripts/test (not in the sanitizer pass: not built there).
if(CABLELASH_BUILD_TESTS)
  enable_testing()  # this folder is added before the top level's tests/
  # One ctest test per pytest file (python.pytest.<file>), so ctest -j runs them at once
  # (the whole folder in one pytest was 74 s on the loaded 2-core machine).
  file(GLOB _pytest_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(_pytest_file IN LISTS _pytest_files)
    get_filename_component(_pytest_name ${_pytest_file} NAME_WE)
    string(REGEX REPLACE "^test_" "" _pytest_name ${_pytest_name})
    add_test(NAME python.pytest.${_pytest_name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${_pytest_file})
    set_tests_properties(python.pytest.${_pytest_name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CABLELASH_CLI=$<TARGET_FILE:cablelash>"
      TIMEOUT 300)
  endforeach()
  add_test(NAME python.fresh_clone COMMAND ${PROJECT_SOURCE_DIR}/tests/python/fresh_clone_install.sh)
  # A clone and its own build: the deep lane (.ci/run; tests/CMakeLists.txt, "Lanes").
  set_tests_properties(python.fresh_clone PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800 LABELS "python;deep;slow")
  # examples/catheter.py on the measured logs (skips without ../shared).
  if(NOT DEFINED CABLELASH_SHARED_DIR)
    set(CABLELASH_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared")  # tests/ sets the cache value later
  endif()
  add_test(NAME python.example_catheter
    COMMAND ${PROJECT_SOURCE_DIR}/tests/python/example_catheter.sh ${Python_EXECUTABLE} $<TARGET_FILE:cablelash>
            ${PROJECT_BINARY_DIR}/python-example ${CABLELASH_SHARED_DIR})
  set_tests_properties(python.example_catheter PROPERTIES LABELS shared-data SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  # The README's Python block on the measured logs, against the command (skips without ../shared).
  add_test(NAME python.readme_example
    COMMAND ${PROJECT_SOURCE_DIR}/tests/python/readme_example.sh ${Python_EXECUTABLE} $<TARGET_FILE:cablelash>
            ${PROJECT_BINARY_DIR}/python-readme-example ${CABLELASH_SHARED_DIR})
  set_tests_properties(python.readme_example PROPERTIES LABELS shared-data SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  # The module and its stubs are built by `all` (ALL), so ctest finds them.
  add_custom_target(cablelash_python_all ALL DEPENDS _cablelash_stub)
endif()
