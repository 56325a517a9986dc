#pragma once
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gravelsim/circuit/circuit.hpp"
#include "gravelsim/circuit/external_signal.hpp"
#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/netlist/ast.hpp"

namespace gravelsim {

class SourceManager;

// A `--param NAME=VALUE` from the command line; `value` carries a location in
// the pseudo-file "<command line>" so its errors point at it too.
struct ParameterOverride {
    std::string name;
    netlist::Value value;
    // Where the name is written, for "matches no .param"; when not valid,
    // that error points at the value.
    SourceLoc name_loc{};
};

struct ElaborationOptions {
    std::vector<ParameterOverride> overrides;
    // Nested subcircuits multiply; past this many flattened elements (or
    // subcircuit instances), stop.
    std::size_t max_elements = 20'000'000;
    // Subcircuit instances inside instances; deeper is an error, not a stack overflow.
    std::size_t max_instance_depth = 256;
    // To resolve file names on cards (.road ... csv file=) relative to the netlist.
    const SourceManager* sources = nullptr;
    // Independent sources whose value an FMU's importer sets: each named
    // source takes its signal instead of its written time function, and a
    // name that is no such source is an error.
    std::vector<ExternalInput> external_inputs;
    // The circuit temperature (C) over .temp and .options temp=: one point of
    // a .dc TEMP sweep.
    std::optional<double> temperature;
};

// AST -> flat Circuit: parameters resolved, subcircuits flattened to
// "x1.name" paths, element cards built through the element registry,
// analysis cards read, probes bound. Problems go to `diags`; the circuit is
// usable only if no error was reported.
std::unique_ptr<Circuit> elaborate(const netlist::Netlist& netlist, const ElaborationOptions& options,
                                   Diagnostics& diags);

// The same, for a netlist elaborated once: each top-level element card's
// items are freed as soon as its element is built, so a huge flat netlist
// does not hold its syntax tree and its circuit in memory at the same time.
// Dot cards, subcircuit definitions and the title stay.
std::unique_ptr<Circuit> elaborate_consuming(netlist::Netlist& netlist, const ElaborationOptions& options,
                                             Diagnostics& diags);

}  // namespace gravelsim
