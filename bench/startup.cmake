# Start-up: bench/startup_compare.py times `cablelash --version` against this C++ hello
# world (the C++ runtime only), the same linking OpenCV's imgcodecs (when found) and
# /bin/true in one run.
add_executable(startup_hello ${CMAKE_CURRENT_SOURCE_DIR}/startup_hello.cpp)
find_package(OpenCV QUIET COMPONENTS core imgcodecs)
if(OpenCV_FOUND)
  add_executable(startup_hello_imgcodecs ${CMAKE_CURRENT_SOURCE_DIR}/startup_hello_imgcodecs.cpp)
  target_link_libraries(startup_hello_imgcodecs PRIVATE opencv_imgcodecs)
endif()
