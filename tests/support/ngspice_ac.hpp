#pragma once
// Runs ngspice's small-signal analysis as a reference for .ac cross-checks.
#include "support/ngspice_runner.hpp"

namespace gravelsim::test_support {

// `ac ac_args` (e.g. "dec 10 1 1k"): real vectors such as vm(out), vp(out),
// vdb(out), vr(out), vi(out) at every frequency, in NgspiceTable::time.
inline std::optional<NgspiceTable> run_ngspice_ac(const std::string& netlist_text_without_control,
                                                  const std::string& ac_args,
                                                  const std::vector<std::string>& vectors) {
    return run_ngspice_analysis(netlist_text_without_control, "ac " + ac_args, vectors);
}

}  // namespace gravelsim::test_support
