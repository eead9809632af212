# bench/python_compare.py's C++ peer: the library's identify on arrays in memory.
add_executable(cablelash_identify_in_memory identify_in_memory.cpp)
target_link_libraries(cablelash_identify_in_memory PRIVATE cablelash::identify cablelash_warnings)
