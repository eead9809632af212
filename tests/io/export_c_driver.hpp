#pragma once
// Compiles `cablelash export`'s C with the system's C compiler (cc, as a controller's build
// would: C99, every warning an error, no contraction) beside a small C driver, feeds it
// desired samples and reads its commands back, every number in hex (%a), so nothing is
// rounded between the generated code and the test.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cablelash/io/export_c.hpp"
#include "test_folder.hpp"

namespace cablelash::testing {

/// The driver: "side n" then n desired samples in, n commands out (%a of the real type
/// widened to double, exact for float too).
inline const char* kExportDriver = R"(#include <stdio.h>
#include <stdlib.h>
#include "gen.h"
int main(int argc, char **argv) {
  FILE *in, *out;
  int side = 0;
  long n = 0, k;
  char line[128];
  gen_state s;
  if (argc != 3) return 2;
  in = fopen(argv[1], "r");
  out = fopen(argv[2], "w");
  if (!in || !out || fscanf(in, "%d %ld\n", &side, &n) != 2) return 2;
  for (k = 0; k < n; ++k) {
    double u_d;
    gen_real v;
    if (!fgets(line, sizeof line, in)) return 3;
    u_d = strtod(line, NULL);
    if (k == 0) gen_reset(&s, (gen_real)u_d, side);
    v = gen_step(&s, (gen_real)u_d);
    fprintf(out, "%a\n", (double)v);
  }
  fclose(out);
  return 0;
}
)";

/// Writes the pair as gen.c/gen.h (prefix "gen"), compiles it with the driver and runs it on
/// `u_d`; the commands, one per sample. Fails the test (empty result) on a compiler warning.
inline std::vector<double> run_generated(const GeneratedC& g, const std::vector<double>& u_d, int side,
                                         const std::string& name, bool libm = false) {
  namespace fs = std::filesystem;
  const fs::path dir = test_folder(name);
  std::ofstream(dir / "gen.c") << g.source;
  std::ofstream(dir / "gen.h") << g.header;
  std::ofstream(dir / "driver.c") << kExportDriver;
  {
    std::ofstream in(dir / "in.txt");
    in << side << " " << u_d.size() << "\n";
    char buf[64];
    for (double x : u_d) {
      std::snprintf(buf, sizeof buf, "%a\n", x);
      in << buf;
    }
  }
  const std::string d = dir.string();
  const std::string compile = "cd '" + d + "' && cc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -ffp-contract=off "
                              "-o driver driver.c gen.c" + (libm ? " -lm" : "") + " > cc.txt 2>&1";
  if (std::system(compile.c_str()) != 0) {
    std::ifstream log(dir / "cc.txt");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    ADD_FAILURE() << "the generated C does not compile warning-free:\n" << text;
    return {};
  }
  if (std::system(("cd '" + d + "' && ./driver in.txt out.txt").c_str()) != 0) {
    ADD_FAILURE() << "the driver failed";
    return {};
  }
  std::vector<double> v;
  std::ifstream out(dir / "out.txt");
  std::string line;
  while (std::getline(out, line)) v.push_back(std::strtod(line.c_str(), nullptr));
  return v;
}

/// compensate's convention for the side before the first motion (inverse.hpp), written
/// out: the first backward (at 0 forward) difference beyond the dead band.
inline int first_motion(const std::vector<double>& u_d, double dead_band) {
  for (std::size_t k = 1; k < u_d.size(); ++k) {
    const double d = u_d[k] - u_d[k - 1];
    if (d > dead_band) return 1;
    if (d < -dead_band) return -1;
  }
  return 0;
}

}  // namespace cablelash::testing
