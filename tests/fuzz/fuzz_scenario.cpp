// Scenario files and `--set KEY=VALUE`: the first line of the input is an override, the
// rest a scenario file; either way a valid scenario or a cablelash::Error.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/plant/scenario.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t nl = all.find('\n');
  const std::string assignment(all.substr(0, nl));
  const std::string_view body = nl == std::string_view::npos ? std::string_view{} : all.substr(nl + 1);
  std::vector<std::string> overrides;
  if (!assignment.empty()) overrides.push_back(assignment);
  try {
    // A bundled scenario with the override, then the file with it.
    (void)cablelash::load_scenario("laprotek", overrides);
  } catch (const cablelash::Error&) {
  }
  if (body.empty()) return 0;
  const std::string path = cablelash::fuzz::scratch_file(body, ".json");
  try {
    const cablelash::Scenario s = cablelash::load_scenario(path, overrides);
    s.validate(path);  // what was accepted must be valid
  } catch (const cablelash::Error&) {
  }
  return 0;
}
