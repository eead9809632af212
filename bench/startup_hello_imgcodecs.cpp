// The other start-up peer of bench/startup_compare.py: the same hello world linking
// OpenCV's imgcodecs (what cablelash linked for its PNGs before libpng), to show what that
// library alone costs at start-up on this machine.
#include <cstdio>

#include <opencv2/imgcodecs.hpp>

int main(int argc, char**) {
  if (argc > 1) return cv::haveImageWriter(".png") ? 0 : 1;  // a real use: the library is linked
  std::puts("hello 0.0.0");
  return 0;
}
