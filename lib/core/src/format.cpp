#include "cablelash/core/format.hpp"

#include "cablelash/core/error.hpp"

namespace cablelash {

std::string format_number(double x) {
  if (!std::isfinite(x)) throw DataError("cannot write a non-finite number (" + message_number(x) + ")");
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), res.ptr);
}

}  // namespace cablelash
