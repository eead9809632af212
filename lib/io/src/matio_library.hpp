#pragma once
// matio, loaded the first time a MAT file is read (dlopen by its soname), not linked:
// matio brings HDF5 and 20-odd libraries with it, and every command would load them at
// start-up (e2e.promises.startup_libraries: at most 40). matio.h gives the types.
#include <matio.h>

#include <string>

namespace cablelash::mat_internal {

/// The seven matio functions the reader calls.
struct MatioLibrary {
  decltype(&Mat_LogInitFunc) log_init_func;
  decltype(&Mat_Open) open;
  decltype(&Mat_Close) close;
  decltype(&Mat_VarReadNextInfo) var_read_next_info;
  decltype(&Mat_VarRead) var_read;
  decltype(&Mat_VarFree) var_free;
  decltype(&Mat_SizeOfClass) size_of_class;
};

/// matio's functions, loaded once; throws DataError naming `path` and the library when it
/// cannot be loaded (the MAT file is then refused, as in a build without matio).
const MatioLibrary& matio_library(const std::string& path);

}  // namespace cablelash::mat_internal
