#pragma once
// A probe call written as one raw value, "v(a,b)" on the right of WHEN
// x=v(a,b) or of an axis key x=a(seat): the grouper keeps such a value as
// text, so the measurement cards split it themselves.
#include <optional>
#include <string>
#include <vector>

#include "gravelsim/netlist/ast.hpp"

namespace gravelsim {

struct WrittenCall {
    std::string function;
    std::vector<netlist::Value> args;  // each with its own location
    SourceLoc name_loc;
};

// nullopt where `v` is braced or no call of a function named by letters.
std::optional<WrittenCall> split_written_call(const netlist::Value& v);

}  // namespace gravelsim
