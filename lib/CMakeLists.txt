# cablelash_core: everything but argument parsing and plotting. One header per concept
# in include/cablelash/, its implementation in src/.
configure_file(include/cablelash/version.hpp.in
  ${PROJECT_BINARY_DIR}/generated/cablelash/version.hpp @ONLY)

add_library(cablelash_core
  # foundation: model, inverses, trajectories, files
  src/file_io.cpp
  src/csv_writer.cpp
  src/backlash.cpp
  src/params_io.cpp
  src/second_order_filter.cpp
  src/inverse.cpp
  src/trajectory.cpp
  # logs and identification
  src/csv_reader.cpp
  src/moving.cpp
  src/identify.cpp
  src/rls.cpp
  # the cable-conduit plant on SUNDIALS CVODE
  src/cvode.cpp
  src/cable_plant.cpp
  src/scenario.cpp
  src/simulate.cpp
  src/closed_loop.cpp
)
# The bundled scenarios are compiled into the library (scenario.cpp includes them).
foreach(_scenario laprotek polymer)
  string(TOUPPER ${_scenario} _upper)
  set(_file ${PROJECT_SOURCE_DIR}/data/scenarios/${_scenario}.json)
  file(READ ${_file} CABLELASH_SCENARIO_${_upper})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_file})
endforeach()
configure_file(src/scenario_bundled.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/plant_generated/scenario_bundled.hpp @ONLY)
target_include_directories(cablelash_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/plant_generated)
add_library(cablelash::core ALIAS cablelash_core)
set_target_properties(cablelash_core PROPERTIES EXPORT_NAME core OUTPUT_NAME cablelash)

target_include_directories(cablelash_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

target_link_libraries(cablelash_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE Ceres::ceres SUNDIALS::cvode_shared SUNDIALS::sunlinsolband_shared
          SUNDIALS::sunmatrixband_shared SUNDIALS::nvecserial_shared TBB::tbb
          $<BUILD_INTERFACE:cablelash_warnings> $<BUILD_INTERFACE:cablelash_sanitizers>)
# Sanitizer flags must reach whoever links the library inside this build.
target_link_libraries(cablelash_core INTERFACE $<BUILD_INTERFACE:cablelash_sanitizers>)
