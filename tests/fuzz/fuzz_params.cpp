// params.json on arbitrary bytes: a valid backlash or a cablelash::Error.
#include <cmath>
#include <cstdint>
#include <string_view>

#include "cablelash/core/error.hpp"
#include "cablelash/io/params_io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      cablelash::fuzz::scratch_file(std::string_view(reinterpret_cast<const char*>(data), size), ".json");
  try {
    const cablelash::ParamsFile f = cablelash::read_params_file(path);
    cablelash::fuzz::expect(std::isfinite(f.params.m) && f.params.m > 0 && f.params.c_l <= f.params.c_r,
                            "invalid parameters were accepted");
  } catch (const cablelash::Error&) {
  }
  return 0;
}
