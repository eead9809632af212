// What every native call of the Python module shares (native_support.hpp): numpy arrays
// over library buffers, Ctrl-C while a call runs without the GIL, a command's stdout as
// bytes, and the in-process command runner.
#include "native_support.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <unordered_map>

#include <unistd.h>

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <CLI/CLI.hpp>

#include "cablelash/core/cancel.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/provenance.hpp"
#include "commands.hpp"
#include "progress.hpp"

namespace cablelash_python {

namespace {
/// A library buffer handed to numpy: the vector and the address numpy sees (its key in
/// the registry).
struct Buffer {
  std::vector<double> values;
  const double* key = nullptr;
};
std::mutex g_buffers_mutex;
std::unordered_map<const double*, Buffer*> g_buffers;  //!< the live buffers behind our arrays
}  // namespace

OwnedArray to_numpy(std::vector<double>&& values) {
  auto* buffer = new Buffer{std::move(values)};
  buffer->key = buffer->values.data();
  if (buffer->key != nullptr) {
    const std::lock_guard<std::mutex> lock(g_buffers_mutex);
    g_buffers[buffer->key] = buffer;
  }
  nb::capsule free_when_done(buffer, [](void* p) noexcept {
    auto* b = static_cast<Buffer*>(p);
    {
      const std::lock_guard<std::mutex> lock(g_buffers_mutex);
      g_buffers.erase(b->key);
    }
    delete b;
  });
  return OwnedArray(buffer->values.data(), {buffer->values.size()}, free_when_done);
}

bool is_library_buffer(const double* data, std::size_t size) {
  const std::lock_guard<std::mutex> lock(g_buffers_mutex);
  const auto it = g_buffers.find(data);
  return it != g_buffers.end() && it->second->values.size() == size;
}

// ---------------------------------------------------------------- Ctrl-C

std::atomic<bool> g_interrupted{false};
pthread_t g_main_thread;

extern "C" void on_interrupt(int) {
  g_interrupted.store(true);
  cablelash::request_cancel();  // the library's loops stop at their next check (cancel.hpp)
}

InterruptScope::InterruptScope() : active_(pthread_equal(pthread_self(), g_main_thread) != 0) {
  if (!active_) return;
  g_interrupted.store(false);
  cablelash::reset_cancel();
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &previous_);
}

InterruptScope::~InterruptScope() {
  if (!active_) return;
  sigaction(SIGINT, &previous_, nullptr);
  cablelash::reset_cancel();
}

bool InterruptScope::interrupted() const { return active_ && g_interrupted.load(); }

/// KeyboardInterrupt, with the GIL held again.
void raise_if_interrupted(bool interrupted) {
  if (!interrupted) return;
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw nb::python_error();
}

// ---------------------------------------------------------------- stdout capture

StdoutCapture::StdoutCapture() {
  std::cout.flush();
  std::fflush(stdout);
  file_ = std::tmpfile();
  if (file_ == nullptr) throw cablelash::OutputError("cannot create a temporary file for the command's stdout");
  saved_ = ::dup(1);
  ::dup2(::fileno(file_), 1);
}

StdoutCapture::~StdoutCapture() {
  restore();
  if (file_) std::fclose(file_);
}

std::string StdoutCapture::take() {
  restore();
  std::string bytes;
  std::rewind(file_);
  char buffer[65536];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file_)) > 0) bytes.append(buffer, n);
  return bytes;
}

void StdoutCapture::restore() {
  if (saved_ < 0) return;
  std::cout.flush();
  std::fflush(stdout);
  ::dup2(saved_, 1);
  ::close(saved_);
  saved_ = -1;
}

// ---------------------------------------------------------------- commands

std::mutex g_call;

nb::bytes run_command(const std::vector<std::string>& args, bool capture) {
  if (args.empty()) throw cablelash::UsageError("run_command: give the subcommand and its arguments");
  std::string captured;
  bool interrupted = false;
  {
    nb::gil_scoped_release unlocked;
    const std::lock_guard<std::mutex> one_call(g_call);
    CLI::App app{"cablelash"};
    app.name("cablelash");
    app.require_subcommand(1);
    app.fallthrough(false);
    cablelash::cli::add_commands(app);
    // The files record the equivalent command line: `cablelash ARGS...` in this folder.
    cablelash::Invocation inv;
    inv.argv = {"cablelash"};
    inv.argv.insert(inv.argv.end(), args.begin(), args.end());
    inv.cwd = std::filesystem::current_path().string();
    cablelash::set_invocation(inv);
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
    InterruptScope scope;
    cablelash::cli::progress_hook = [&scope] {
      if (scope.interrupted()) throw Interrupted{};
    };
    struct ClearHook {
      ~ClearHook() { cablelash::cli::progress_hook = nullptr; }
    } clear;
    std::optional<StdoutCapture> capture_scope;
    if (capture) capture_scope.emplace();
    try {
      try {
        app.parse(reversed);
      } catch (...) {
        if (scope.interrupted()) throw Interrupted{};  // whatever the stop made the command throw
        throw;
      }
    } catch (const Interrupted&) {
      interrupted = true;
    } catch (const CLI::CallForHelp&) {
      throw cablelash::UsageError("--help: see help(cablelash) or `cablelash " + args.front() + " --help`");
    } catch (const CLI::ParseError& e) {
      throw cablelash::UsageError(std::string(e.what()) + " (see --help)");  // the command's words
    }
    if (capture_scope) captured = capture_scope->take();
    interrupted = interrupted || scope.interrupted();
  }
  if (interrupted) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw nb::python_error();
  }
  return nb::bytes(captured.data(), captured.size());
}

}  // namespace cablelash_python
