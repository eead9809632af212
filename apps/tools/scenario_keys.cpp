// Writes docs/scenario-keys.md (the scenario keys, their units, defaults, rules and
// descriptions) from the field tables, so the docs cannot drift from the code.
#include <exception>
#include <iostream>

#include "cablelash/io/output_set.hpp"
#include "cablelash/plant/scenario.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: cablelash_scenario_keys OUTPUT.md\n";
    return 2;
  }
  try {
    cablelash::OutputSet out;
    out.add(argv[1], cablelash::scenario_keys_markdown());
    out.commit();
  } catch (const std::exception& e) {
    std::cerr << "cablelash_scenario_keys: " << e.what() << "\n";
    return 73;
  }
  return 0;
}
