cmake_minimum_required(VERSION 3.22)
project(cablelash VERSION 0.1.0
  DESCRIPTION "Backlash identification and compensation for cable-conduit drives"
  LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(CABLELASH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CABLELASH_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(CABLELASH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)

# --- dependencies: all from Debian's packages (scripts/setup installs them) ---
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(TBB REQUIRED)

# Warnings as errors on the project's own targets only (never on dependencies).
# -Wno-restrict: GCC 12 at -O3 reports false -Wrestrict positives inside libstdc++'s
# std::string (GCC bug 105329); the warning is not about the project's code.
add_library(cablelash_warnings INTERFACE)
target_compile_options(cablelash_warnings INTERFACE
  $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror>
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)

add_library(cablelash_sanitizers INTERFACE)
if(CABLELASH_SANITIZE)
  target_compile_options(cablelash_sanitizers INTERFACE
    $<BUILD_INTERFACE:-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer>)
  target_link_options(cablelash_sanitizers INTERFACE
    $<BUILD_INTERFACE:-fsanitize=address,undefined>)
endif()

add_subdirectory(lib)
add_subdirectory(apps)

if(CABLELASH_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  add_subdirectory(tests)
endif()

if(CABLELASH_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped")
  endif()
endif()

# --- install: library, headers, and a CMake package for find_package(cablelash) ---
include(CMakePackageConfigHelpers)
install(TARGETS cablelash_core
  EXPORT cablelashTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS cablelash RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY lib/include/cablelash DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/cablelash/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cablelash)
install(EXPORT cablelashTargets NAMESPACE cablelash::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cablelash)
configure_package_config_file(cmake/cablelashConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cablelashConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cablelash)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cablelashConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cablelashConfig.cmake
  ${PROJECT_BINARY_DIR}/cablelashConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cablelash)
