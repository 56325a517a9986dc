#pragma once
// Runs the .dc sweep of a netlist held in a string, in process, for tests
// that check it against closed forms and ngspice.
#include <string>

#include "support/simulate.hpp"

namespace gravelsim::test_support {

// One row per sweep point in ngspice's order (the first source fastest):
// each swept source's value (headed by its name), then the .print dc
// columns. A TEMP or PARAM axis runs through the library's front end
// (LoadedNetlist), which elaborates the netlist at each of its values; its
// NetlistError propagates. Otherwise fails the test (ADD_FAILURE) on netlist errors and rethrows
// SimulationError.
Table dc_table(const std::string& netlist);

}  // namespace gravelsim::test_support
