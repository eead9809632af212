#pragma once
// The numeric flag checks moved to cli_common.hpp (positive(), non_negative(), in_range(),
// finite()); this header stays so that subcommand files written against it still build.
#include "cli_common.hpp"
