// A build without matio (libmatio-dev missing and CABLELASH_REQUIRE_ALL=OFF): MAT files
// are recognised and refused with what to install, never parsed as CSV text.
#include "cablelash/core/error.hpp"
#include "mat_reader.hpp"

namespace cablelash::mat_internal {

namespace {
[[noreturn]] void refuse(const std::string& path) {
  throw DataError(path + ": a MAT file, and this build of cablelash reads none: install libmatio-dev "
                         "(scripts/setup) and build again, or export the variables to CSV");
}
}  // namespace

std::vector<std::string> read_mat_header(const std::string& path) { refuse(path); }

CsvTable read_mat(const std::string& path, const std::vector<ColumnSelector>&, const CsvReadOptions&) { refuse(path); }

}  // namespace cablelash::mat_internal
