#pragma once
// What every native call of the Python module shares: numpy arrays over library buffers
// (no copy), Ctrl-C while a call runs without the GIL, a command's stdout as bytes, and
// the in-process command runner (run_command). module.cpp binds the calls.
#include <atomic>
#include <csignal>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <mutex>
#include <string>
#include <vector>

#include <pthread.h>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

namespace cablelash_python {

namespace nb = nanobind;

using Array = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using OwnedArray = nb::ndarray<nb::numpy, double, nb::ndim<1>>;

/// A numpy array owning `values` (moved into the array's capsule: no copy).
OwnedArray to_numpy(std::vector<double>&& values);

/// Whether `data` is the start of a live library vector of `size` handed to numpy whole.
bool is_library_buffer(const double* data, std::size_t size);

// ---------------------------------------------------------------- Ctrl-C

/// The thread that imported the module (Python's main thread): only there is SIGINT taken.
extern pthread_t g_main_thread;

struct Interrupted : std::exception {
  [[nodiscard]] const char* what() const noexcept override { return "interrupted (Ctrl-C)"; }
};

/// While a call runs on the main thread, SIGINT sets a flag (Python's handler cannot run
/// without the GIL) and asks the library to stop (request_cancel: its loops throw
/// Cancelled at their next check; a sweep's progress hook throws too); whatever the call
/// then throws, KeyboardInterrupt is raised when it returns (raise_if_interrupted).
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  [[nodiscard]] bool interrupted() const;

 private:
  bool active_;
  struct sigaction previous_ {};
};

/// Runs `work` in an InterruptScope; true where Ctrl-C came (the work stopped, or ended).
template <class Work>
bool interruptible(Work&& work) {
  InterruptScope scope;
  try {
    work();
  } catch (...) {
    if (!scope.interrupted()) throw;
    return true;
  }
  return scope.interrupted();
}

/// KeyboardInterrupt, with the GIL held again.
void raise_if_interrupted(bool interrupted);

// ---------------------------------------------------------------- stdout capture

/// fd 1 into a temporary file while alive (a command's `-o -` output as bytes).
class StdoutCapture {
 public:
  StdoutCapture();
  ~StdoutCapture();
  StdoutCapture(const StdoutCapture&) = delete;
  StdoutCapture& operator=(const StdoutCapture&) = delete;
  std::string take();

 private:
  void restore();
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

// ---------------------------------------------------------------- commands

/// One call at a time touches the process's command line record and the progress hook
/// (globals of the command's code); other Python threads run meanwhile (no GIL held).
extern std::mutex g_call;

/// Runs `cablelash ARGS...` in-process; returns what it wrote to stdout when `capture`.
nb::bytes run_command(const std::vector<std::string>& args, bool capture);

}  // namespace cablelash_python
