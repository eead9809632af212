#pragma once
// A request to stop the work in progress, from outside it (Ctrl-C in the Python module,
// whose signal handler calls request_cancel). Long loops ask between chunks or steps
// (the closed loop every few thousand samples, simulate between samples, identify's
// solver between iterations) and stop with Cancelled; no output set is committed, so no
// file is left. Nothing in the command line requests it: the commands run as before.
#include <atomic>
#include <cstddef>

#include "cablelash/core/error.hpp"

namespace cablelash {

/// The work was stopped on request (the caller that requested it reports it: Python
/// raises KeyboardInterrupt).
class Cancelled : public Error {
 public:
  Cancelled() : Error(ExitCode::internal, "cancelled (Ctrl-C)") {}
};

namespace detail {
extern std::atomic<bool> cancel_flag;  //!< one per process (src/cancel.cpp)
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler stores it");
}  // namespace detail

/// Asks the work in progress to stop (async-signal-safe: one lock-free store).
inline void request_cancel() noexcept { detail::cancel_flag.store(true, std::memory_order_relaxed); }
/// Forgets a request (before the next call).
inline void reset_cancel() noexcept { detail::cancel_flag.store(false, std::memory_order_relaxed); }
[[nodiscard]] inline bool cancel_requested() noexcept { return detail::cancel_flag.load(std::memory_order_relaxed); }
/// Throws Cancelled where a stop was requested.
inline void throw_if_cancelled() {
  if (cancel_requested()) throw Cancelled();
}
/// The same every `period` steps of a loop (a power of two: one mask and a load).
inline void throw_if_cancelled_every(std::size_t step, std::size_t period = 4096) {
  if ((step & (period - 1)) == 0) throw_if_cancelled();
}

}  // namespace cablelash
