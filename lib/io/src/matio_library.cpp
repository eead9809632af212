#include "matio_library.hpp"

#include <dlfcn.h>

#include <mutex>

#include "cablelash/core/error.hpp"

#ifndef CABLELASH_MATIO_SONAME
#define CABLELASH_MATIO_SONAME "libmatio.so.11"
#endif

namespace cablelash::mat_internal {

namespace {

struct Loaded {
  MatioLibrary library{};
  std::string error;  // empty when loaded
};

template <class F>
bool bind(void* handle, const char* name, F& f, std::string& error) {
  void* symbol = ::dlsym(handle, name);
  if (symbol == nullptr) {
    error = std::string(CABLELASH_MATIO_SONAME) + " has no " + name;
    return false;
  }
  f = reinterpret_cast<F>(symbol);
  return true;
}

Loaded load() {
  Loaded l;
  void* handle = ::dlopen(CABLELASH_MATIO_SONAME, RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    l.error = why != nullptr ? why : CABLELASH_MATIO_SONAME " could not be loaded";
    return l;
  }
  MatioLibrary& m = l.library;
  // Kept loaded for the process's life: matio's log callback and HDF5's state live in it.
  if (bind(handle, "Mat_LogInitFunc", m.log_init_func, l.error) && bind(handle, "Mat_Open", m.open, l.error) &&
      bind(handle, "Mat_Close", m.close, l.error) &&
      bind(handle, "Mat_VarReadNextInfo", m.var_read_next_info, l.error) &&
      bind(handle, "Mat_VarRead", m.var_read, l.error) && bind(handle, "Mat_VarFree", m.var_free, l.error) &&
      bind(handle, "Mat_SizeOfClass", m.size_of_class, l.error))
    return l;
  return l;
}

}  // namespace

const MatioLibrary& matio_library(const std::string& path) {
  static const Loaded loaded = load();
  if (!loaded.error.empty())
    throw DataError(path + ": a MAT file, and matio (" CABLELASH_MATIO_SONAME
                           ", Debian: libmatio11) cannot be loaded: " + loaded.error +
                    "; install libmatio-dev (scripts/setup), or export the variables to CSV");
  return loaded.library;
}

}  // namespace cablelash::mat_internal
