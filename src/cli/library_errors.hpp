#pragma once
// The commands over the library's in-memory front end (sens, optimize):
// its errors as the command line reports them.
#include <functional>

namespace gravelsim {

// Runs `body` and returns its exit code; bad input (NetlistError with its
// located diagnostics, std::invalid_argument) is exit 2, an interruption,
// a failed analysis or another runtime error exit 1, each said on stderr
// ("gravelsim: COMMAND: why" for the failures).
int reporting_library_errors(const char* command, const std::function<int()>& body);

}  // namespace gravelsim
