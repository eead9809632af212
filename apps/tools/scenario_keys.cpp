// Writes docs/scenario-keys.md (the scenario keys, their units, defaults, rules and
// descriptions) from the field tables, so the docs cannot drift from the code.
#include <exception>
#include <iostream>

#include "cablelash/io/file_io.hpp"
#include "cablelash/plant/scenario.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: cablelash_scenario_keys OUTPUT.md\n";
    return 2;
  }
  try {
    cablelash::write_file_atomically(argv[1], cablelash::scenario_keys_markdown());
  } catch (const std::exception& e) {
    std::cerr << "cablelash_scenario_keys: " << e.what() << "\n";
    return 73;
  }
  return 0;
}
