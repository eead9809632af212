// The process's one cancellation flag (cancel.hpp).
#include "cablelash/core/cancel.hpp"

namespace cablelash::detail {

std::atomic<bool> cancel_flag{false};

}  // namespace cablelash::detail
