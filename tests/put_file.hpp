#pragma once
// Tests write their fixtures as the commands do: an OutputSet of one file.
#include <string>
#include <string_view>

#include "cablelash/io/output_set.hpp"

namespace testing_files {

inline void put_file(const std::string& path, std::string_view contents) {
  cablelash::OutputSet out;
  out.add(path, std::string(contents));
  out.commit();
}

}  // namespace testing_files
