// The start-up peer of bench/startup_compare.py: a C++ program that prints one line, as
// `cablelash --version` does, linking only the C++ runtime.
#include <cstdio>

int main() {
  std::puts("hello 0.0.0");
  return 0;
}
