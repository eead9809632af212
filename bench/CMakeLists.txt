# Benchmarks (Google Benchmark) and the scripts that compare against other tools.
# Each area keeps its own list; none of these run in CI.
include(${CMAKE_CURRENT_SOURCE_DIR}/plant.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/identify.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sweep.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/adaptive.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/startup.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/models.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/python.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/export.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/compensator.cmake OPTIONAL)
