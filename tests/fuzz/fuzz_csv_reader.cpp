// The CSV reader on arbitrary bytes. Differential: the parallel fast path (tiny pieces)
// and the sequential general parser must give the same table or the same message.
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "cablelash/core/error.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "fuzz_support.hpp"

namespace {

struct Outcome {
  bool ok = false;
  std::string message;
  cablelash::CsvTable table;
};

Outcome read(std::string_view text, const std::vector<cablelash::ColumnSelector>& columns,
             cablelash::CsvReadOptions options) {
  Outcome o;
  try {
    o.table = cablelash::read_csv_text(text, "fuzz.csv", columns, options);
    o.ok = true;
  } catch (const cablelash::Error& e) {
    o.message = e.what();
  }
  return o;
}

bool same_values(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // First byte: which columns and which delimiter; the rest is the file.
  const std::uint8_t control = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  std::vector<cablelash::ColumnSelector> columns{cablelash::ColumnSelector::by_index(1 + (control & 1))};
  if (control & 2) columns.push_back(cablelash::ColumnSelector::parse("v"));
  cablelash::CsvReadOptions options;
  options.delimiter = "\0,;\t"[(control >> 2) & 3];
  options.chunk_bytes = 8 + (control >> 4);  // tiny pieces: many boundaries
  const Outcome fast = read(text, columns, options);
  options.fast_path = false;
  const Outcome slow = read(text, columns, options);
  cablelash::fuzz::expect(fast.ok == slow.ok, "fast and general parsers disagree on success");
  cablelash::fuzz::expect(fast.message == slow.message, "fast and general parsers give different messages");
  if (fast.ok) {
    cablelash::fuzz::expect(fast.table.columns.size() == slow.table.columns.size(), "column count differs");
    for (std::size_t c = 0; c < fast.table.columns.size(); ++c)
      cablelash::fuzz::expect(same_values(fast.table.columns[c], slow.table.columns[c]), "values differ");
    for (const auto& column : fast.table.columns)
      for (double x : column) cablelash::fuzz::expect(std::isfinite(x), "a non-finite value was accepted");
  }
  return 0;
}
