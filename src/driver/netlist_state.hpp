#pragma once
// Internal to the driver's in-memory front end: a loaded netlist's state and
// its elaboration, shared by LoadedNetlist and CoSimulation.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gravelsim/circuit/circuit.hpp"
#include "gravelsim/circuit/external_signal.hpp"
#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/driver/loaded_netlist.hpp"
#include "gravelsim/netlist/ast.hpp"

namespace gravelsim::api {

struct LoadedNetlist::State {
    std::string name;
    SourceManager sources;  // copied per run: its line cache is not thread-safe
    netlist::Netlist parsed;
    std::vector<Override> parameters;  // given at load, under any given at run
    bool strict = false;               // every warning an error (--strict)
    std::vector<Diagnostic> warnings;  // found at load, with their notes
    std::string rendered_warnings;
};

namespace detail {

struct Elaborated {
    SourceManager sources;
    Diagnostics diags;
    std::unique_ptr<Circuit> circuit;
};

// The netlist with the load-time overrides under `extra`, `inputs` bound to
// their sources, at `temperature` (C) where given (a .dc TEMP point) over
// the netlist's own; throws NetlistError on bad input.
Elaborated elaborate_with(const LoadedNetlist::State& state, const std::vector<Override>& extra,
                          std::vector<ExternalInput> inputs = {}, std::optional<double> temperature = {});

[[noreturn]] void throw_bad_input(const Diagnostics& diags, const SourceManager& sources);

// The caller's numeric .options (RunOptions::solver_options) over the netlist's.
void apply_solver_options(const std::vector<std::pair<std::string, double>>& given, SolverOptions& o);

}  // namespace detail
}  // namespace gravelsim::api
