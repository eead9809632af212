# Start-up: bench/startup_compare.py times `cablelash --version` against this C++ hello
# world (the C++ runtime only) and /bin/true in one run.
add_executable(startup_hello ${CMAKE_CURRENT_SOURCE_DIR}/startup_hello.cpp)
