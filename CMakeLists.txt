cmake_minimum_required(VERSION 3.22)
project(cablelash VERSION 0.2.0
  DESCRIPTION "Backlash identification and compensation for cable-conduit drives"
  LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(BUILD_SHARED_LIBS "Build the modules as shared libraries" OFF)
option(CABLELASH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CABLELASH_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(CABLELASH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CABLELASH_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; implies CABLELASH_SANITIZE)" OFF)
option(CABLELASH_PYTHON "Build the Python module cablelash (python/; nanobind from the Python found)" OFF)
option(CABLELASH_WERROR "Treat warnings of the project's own code as errors" ON)
if(CABLELASH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CABLELASH_FUZZ=ON needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(CABLELASH_SANITIZE ON)
endif()

include(GNUInstallDirs)

# `pip install .` (scikit-build-core sets SKBUILD): ccache where installed, as the
# developers' builds use it; CCACHE_BASEDIR makes a clone's paths hit the same cache.
if(DEFINED SKBUILD AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(CABLELASH_CCACHE ccache)
  if(CABLELASH_CCACHE)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CABLELASH_CCACHE})
  endif()
endif()

# --- dependencies: all from Debian's packages (scripts/setup installs them) ---
# Only Eigen is required: each module is built when its dependencies are found (or
# required with CABLELASH_REQUIRE_ALL=ON, the default, so a missing one is an error and
# not a silently smaller build). See README, "Architecture".
option(CABLELASH_REQUIRE_ALL "Fail when a dependency of any module is missing" ON)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
set(_req)
if(CABLELASH_REQUIRE_ALL)
  set(_req REQUIRED)
endif()
find_package(nlohmann_json 3.10 ${_req})
find_package(TBB ${_req})
find_package(Ceres 2.1 ${_req})
# SUNDIALS: the 6.x API (realtype, CVodeSetErrHandlerFn, SUNContext_Create(NULL, ...)).
find_package(SUNDIALS 6.4...<7 ${_req})
find_package(CLI11 2.1 ${_req})
find_package(NLopt 2.7 ${_req})  # eval: sweep --refine (Debian: libnlopt-cxx-dev)
find_package(OpenCV 4.6 QUIET COMPONENTS core imgproc freetype)
find_package(PNG QUIET)  # figures' PNG bytes (Debian: libpng-dev); not OpenCV's imgcodecs
set(_plots_found OFF)
if(OpenCV_FOUND AND PNG_FOUND)
  set(_plots_found ON)
endif()
option(CABLELASH_WITH_PLOTS "Build the plot module (OpenCV, libpng) and the report's figures" ${_plots_found})
if(CABLELASH_WITH_PLOTS AND NOT _plots_found)
  message(FATAL_ERROR "CABLELASH_WITH_PLOTS=ON needs OpenCV 4.6 (Debian: libopencv-dev) and libpng (libpng-dev)")
endif()

set(CABLELASH_MODULE_io ${nlohmann_json_FOUND})
if(NOT TBB_FOUND)
  set(CABLELASH_MODULE_io OFF)
endif()
set(CABLELASH_MODULE_identify OFF)
set(CABLELASH_MODULE_plant OFF)
if(CABLELASH_MODULE_io AND Ceres_FOUND)
  set(CABLELASH_MODULE_identify ON)
endif()
if(CABLELASH_MODULE_io AND SUNDIALS_FOUND)
  set(CABLELASH_MODULE_plant ON)
endif()
set(CABLELASH_MODULE_eval OFF)
if(CABLELASH_MODULE_identify AND CABLELASH_MODULE_plant AND NLopt_FOUND)
  set(CABLELASH_MODULE_eval ON)
endif()
set(CABLELASH_MODULE_plot OFF)
if(CABLELASH_WITH_PLOTS AND CABLELASH_MODULE_io)
  set(CABLELASH_MODULE_plot ON)
endif()
# The report renders its Markdown to HTML with CommonMark (Debian: libcmark-dev); its
# figures come from the plot module when that is built.
# Through pkg-config: Debian's cmark CMake package names a `cmark` program that
# libcmark-dev does not ship, so find_package(cmark) fails.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(CMARK QUIET IMPORTED_TARGET libcmark>=0.29)
endif()
# MATLAB logs (.mat v5, and v7.3 through HDF5; docs/matlab.md) with matio (Debian:
# libmatio-dev), private to the io module. Without it io recognises .mat files and
# refuses them, naming the package.
if(PkgConfig_FOUND)
  pkg_check_modules(MATIO QUIET IMPORTED_TARGET matio>=1.5)
endif()
if(NOT MATIO_FOUND AND CABLELASH_REQUIRE_ALL AND CABLELASH_MODULE_io)
  message(FATAL_ERROR "reading MATLAB logs needs matio (Debian: libmatio-dev)")
endif()
set(CABLELASH_MODULE_report OFF)
if(CABLELASH_MODULE_identify AND CMARK_FOUND)
  set(CABLELASH_MODULE_report ON)
elseif(CABLELASH_REQUIRE_ALL)
  message(FATAL_ERROR "the report module needs CommonMark (Debian: libcmark-dev)")
endif()
set(CABLELASH_APP OFF)
if(CABLELASH_MODULE_eval AND CLI11_FOUND)
  set(CABLELASH_APP ON)
endif()
message(STATUS "cablelash modules: core io=${CABLELASH_MODULE_io} identify=${CABLELASH_MODULE_identify} "
               "plant=${CABLELASH_MODULE_plant} eval=${CABLELASH_MODULE_eval} plot=${CABLELASH_MODULE_plot} "
               "report=${CABLELASH_MODULE_report} matio=${MATIO_FOUND} "
               "app=${CABLELASH_APP}")

# Warnings as errors on the project's own targets only (never on dependencies).
# -Wno-restrict: GCC 12 at -O3 reports false -Wrestrict positives inside libstdc++'s
# std::string (GCC bug 105329); the warning is not about the project's code.
add_library(cablelash_warnings INTERFACE)
target_compile_options(cablelash_warnings INTERFACE
  $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  $<$<BOOL:${CABLELASH_WERROR}>:$<BUILD_INTERFACE:-Werror>>
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)

add_library(cablelash_sanitizers INTERFACE)
# The sanitizer build's optimisation, after the build type's flags (the last -O and -g win):
# GCC's instrumentation of inlined Eigen/Ceres code is most of that build's time, and -Og
# compiled lib/eval/src/adaptive.cpp in 35 s where RelWithDebInfo's -O2 -g took 81 s (idle,
# one TU); -g1 keeps the line tables the sanitizers' reports print. Empty: the build type's.
set(CABLELASH_SANITIZE_OPT "-Og;-g1" CACHE STRING "Optimisation flags of the sanitizer build")
if(CABLELASH_SANITIZE)
  target_compile_options(cablelash_sanitizers INTERFACE
    $<BUILD_INTERFACE:${CABLELASH_SANITIZE_OPT}>
    $<BUILD_INTERFACE:-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer>
    $<$<BOOL:${CABLELASH_FUZZ}>:$<BUILD_INTERFACE:-fsanitize=fuzzer-no-link>>
    # GCC's -Wmaybe-uninitialized gives false positives under -fsanitize (inside
    # libstdc++'s <regex> and Eigen's moves); the Release build keeps the warning.
    $<$<CXX_COMPILER_ID:GNU>:$<BUILD_INTERFACE:-Wno-maybe-uninitialized>>)
  target_link_options(cablelash_sanitizers INTERFACE
    $<BUILD_INTERFACE:-fsanitize=address,undefined>)
endif()

add_subdirectory(lib)
if(CABLELASH_APP)
  add_subdirectory(apps)
  add_subdirectory(examples)  # realtime_loop (eval's backlash plant)
endif()

if(CABLELASH_PYTHON)
  if(NOT CABLELASH_APP)
    message(FATAL_ERROR "CABLELASH_PYTHON=ON needs every module of the command (CLI11, eval)")
  endif()
  add_subdirectory(python)
endif()

if(CABLELASH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(CABLELASH_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  add_subdirectory(tests)
endif()

if(CABLELASH_BUILD_BENCH AND CABLELASH_APP)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped")
  endif()
endif()

# --- install: the modules' libraries and headers (lib/CMakeLists.txt), the command, and a
# CMake package with one component per module: find_package(cablelash COMPONENTS core identify)
include(CMakePackageConfigHelpers)
if(CABLELASH_APP)
  install(TARGETS cablelash RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(TARGET cablelash-figures)  # plot, report and demo, run by cablelash from beside it
    install(TARGETS cablelash-figures RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
get_property(CABLELASH_INSTALLED_MODULES GLOBAL PROPERTY CABLELASH_MODULES)
configure_package_config_file(cmake/cablelashConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cablelashConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cablelash)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cablelashConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cablelashConfig.cmake
  ${PROJECT_BINARY_DIR}/cablelashConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cablelash)
