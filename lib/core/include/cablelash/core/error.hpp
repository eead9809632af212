#pragma once
// Errors of cablelash. Each kind carries the process exit code the `cablelash` command
// returns for it (see README, "Exit codes"), so apps/ maps any failure to a status in one
// place. Messages say where and what: "log.csv:57:2: 'abc' is not a number (column "v")".
#include <stdexcept>
#include <string>

#include "cablelash/core/format.hpp"

namespace cablelash {

/// Process exit codes (sysexits.h values where one fits).
enum class ExitCode : int {
  ok = 0,
  usage = 2,           ///< bad command line
  data = 65,           ///< bad input data (EX_DATAERR)
  no_input = 66,       ///< input missing or unreadable (EX_NOINPUT)
  internal = 70,       ///< solver or internal failure (EX_SOFTWARE)
  cannot_create = 73,  ///< output cannot be written (EX_CANTCREAT)
};

/// Base of every error cablelash throws on purpose.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  [[nodiscard]] ExitCode code() const noexcept { return code_; }

 private:
  ExitCode code_;
};

/// A command-line or option value that makes no sense (exit 2).
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& m) : Error(ExitCode::usage, m) {}
};

/// Input data that is malformed or cannot support the requested computation (exit 65).
class DataError : public Error {
 public:
  explicit DataError(const std::string& m) : Error(ExitCode::data, m) {}
};

/// An input file that does not exist or cannot be read (exit 66).
class InputError : public Error {
 public:
  explicit InputError(const std::string& m) : Error(ExitCode::no_input, m) {}
};

/// An output file that cannot be written (exit 73).
class OutputError : public Error {
 public:
  explicit OutputError(const std::string& m) : Error(ExitCode::cannot_create, m) {}
};

/// A numerical solver that failed (CVODE flag, Ceres failure) (exit 70).
class SolverError : public Error {
 public:
  explicit SolverError(const std::string& m) : Error(ExitCode::internal, m) {}
};

}  // namespace cablelash
