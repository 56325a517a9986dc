#pragma once
// What `gravelsim fmu` writes into an FMU beside the netlist, and what the
// FMU's runtime reads back: one plain-text manifest, and the one rule that
// numbers the variables, so modelDescription.xml and the runtime agree.
#include <string>
#include <vector>

#include "gravelsim/driver/cosimulation.hpp"

namespace gravelsim::api {

struct FmuManifest {
    std::string guid;
    std::string netlist;               // its path inside resources/
    std::vector<Override> parameters;  // --param at export: the start values
    std::vector<std::string> inputs;   // --input elements, in order
};

// Lines "key value"; '#' starts a comment. Throws std::runtime_error naming the line.
std::string write_manifest(const FmuManifest& manifest);
FmuManifest read_manifest(const std::string& text);

enum class FmuVariableKind { parameter, calculated_parameter, input, output };

struct FmuVariable {
    unsigned value_reference;  // its position in ModelVariables, from 0
    FmuVariableKind kind;
    std::size_t index;         // into the interface's parameters, inputs or outputs
    std::string name;
};

// Parameters (free and calculated, in netlist order), then inputs, then
// outputs. Throws std::runtime_error when two variables would share a name.
std::vector<FmuVariable> fmu_variables(const CoSimulationInterface& interface);

}  // namespace gravelsim::api
