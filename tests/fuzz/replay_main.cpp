// The fuzz targets as regression tests in the ordinary build (gcc, no libFuzzer): each
// input of the target's seed corpus (tests/fuzz/corpus/<target>/, where every crash found
// is kept as a case) through LLVMFuzzerTestOneInput once. A broken invariant aborts, an
// exception other than cablelash::Error escapes: either fails the test. The long budget
// (libFuzzer, clang, ASan + UBSan: fuzz.run) is the deep lane's (.ci/run).
//   fuzz_replay_<target> FILE_OR_FOLDER...
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (const char* tmp = std::getenv("TMPDIR")) fs::create_directories(tmp);  // fuzz::scratch_file's folder
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const fs::path p(argv[i]);
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) inputs.push_back(e.path());
    } else if (fs::is_regular_file(p)) {
      inputs.push_back(p);
    } else {
      std::fprintf(stderr, "fuzz replay: no file or folder %s\n", argv[i]);
      return 66;
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "fuzz replay: no input (a corpus folder is empty?)\n");
    return 66;
  }
  std::sort(inputs.begin(), inputs.end());
  std::size_t bytes = 0;
  for (const auto& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "fuzz replay: %s (%zu bytes)\n", p.c_str(), data.size());
    // The empty input too, as libFuzzer always tries it.
    (void)LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
    bytes += data.size();
  }
  (void)LLVMFuzzerTestOneInput(nullptr, 0);
  std::printf("fuzz replay: %zu inputs (%zu bytes) and the empty input, no crash\n", inputs.size(), bytes);
  return 0;
}
