# bench/python_compare.py's C++ peer: the library's identify on arrays in memory.
add_executable(cablelash_identify_in_memory identify_in_memory.cpp)
target_link_libraries(cablelash_identify_in_memory PRIVATE cablelash::identify cablelash_warnings)
# Its evaluate peer: run_evaluate on the same request in memory.
add_executable(cablelash_evaluate_in_memory evaluate_in_memory.cpp)
target_link_libraries(cablelash_evaluate_in_memory PRIVATE cablelash::eval cablelash_warnings)
