# cablelash::core — Eigen only: errors, units, formatting, the backlash model, inverses,
# the smoothing filter, trajectories.
configure_file(include/cablelash/core/version.hpp.in
  ${PROJECT_BINARY_DIR}/generated/cablelash/core/version.hpp @ONLY)
cablelash_module(core
  SOURCES src/budget.cpp src/format.cpp src/series.cpp src/backlash.cpp src/backlash_model.cpp src/pi_model.cpp src/rate_pi_model.cpp src/pi_inverse.cpp src/compensator.cpp src/second_order_filter.cpp src/inverse.cpp src/trajectory.cpp src/provenance.cpp src/cancel.cpp
  DEPENDS Eigen3::Eigen)
target_include_directories(cablelash_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
install(FILES ${PROJECT_BINARY_DIR}/generated/cablelash/core/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cablelash/core)
