# A project outside cablelash that consumes the installed package, as a user's would.
cmake_minimum_required(VERSION 3.22)
project(cablelash_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(cablelash 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE cablelash::core)
