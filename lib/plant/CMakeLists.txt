# cablelash::plant — io + SUNDIALS: the CVODE wrapper, the cable-conduit plant, sensors,
# scenarios, simulation.
cablelash_module(plant
  SOURCES src/cvode.cpp src/band_lu.cpp src/fast_vector.cpp src/cable_plant.cpp src/scenario.cpp src/simulate.cpp src/simulate_options.cpp src/cable_backlash.cpp
  DEPENDS cablelash::io
  PRIVATE_DEPENDS SUNDIALS::cvode_shared SUNDIALS::sunlinsolband_shared
                  SUNDIALS::sunmatrixband_shared SUNDIALS::nvecserial_shared)
# The bundled scenarios are compiled into the library (scenario.cpp includes them).
foreach(_scenario laprotek polymer)
  string(TOUPPER ${_scenario} _upper)
  set(_file ${PROJECT_SOURCE_DIR}/data/scenarios/${_scenario}.json)
  file(READ ${_file} CABLELASH_SCENARIO_${_upper})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_file})
endforeach()
configure_file(src/scenario_bundled.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/plant_generated/scenario_bundled.hpp @ONLY)
target_include_directories(cablelash_plant PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/plant_generated)
