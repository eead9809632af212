#pragma once
// Test support: the message of the error a call throws, so a test can check that it
// names the file, line, column or field at fault.
#include <string>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"

namespace cablelash::testing {

/// The message of the `E` that `f()` throws; a test failure if it throws nothing or
/// something else.
template <class E, class F>
std::string error_message(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an error of the requested kind";
  return "";
}

/// The message of the DataError that `f()` throws.
template <class F>
std::string data_error(F f) {
  return error_message<DataError>(f);
}

}  // namespace cablelash::testing
