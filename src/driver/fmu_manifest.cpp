#include "gravelsim/driver/fmu_manifest.hpp"

#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace gravelsim::api {

std::string write_manifest(const FmuManifest& m) {
    std::string out = "# gravelsim FMU manifest: written by gravelsim fmu, read by the FMU's runtime\n";
    out += fmt::format("guid {}\nnetlist {}\n", m.guid, m.netlist);
    for (const auto& p : m.parameters) out += fmt::format("param {}={}\n", p.name, p.value);
    for (const auto& input : m.inputs) out += fmt::format("input {}\n", input);
    return out;
}

FmuManifest read_manifest(const std::string& text) {
    FmuManifest m;
    std::istringstream lines(text);
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
        ++number;
        if (line.empty() || line[0] == '#') continue;
        const auto space = line.find(' ');
        const std::string key = line.substr(0, space);
        const std::string value = space == std::string::npos ? std::string() : line.substr(space + 1);
        if (value.empty()) throw std::runtime_error(fmt::format("manifest line {}: '{}' without a value", number, key));
        if (key == "guid") m.guid = value;
        else if (key == "netlist") m.netlist = value;
        else if (key == "input") m.inputs.push_back(value);
        else if (key == "param") {
            const auto equals = value.find('=');
            if (equals == std::string::npos || equals == 0)
                throw std::runtime_error(fmt::format("manifest line {}: expected param NAME=VALUE", number));
            m.parameters.push_back({value.substr(0, equals), value.substr(equals + 1)});
        } else {
            throw std::runtime_error(fmt::format("manifest line {}: unknown key '{}'", number, key));
        }
    }
    if (m.guid.empty() || m.netlist.empty()) throw std::runtime_error("manifest: guid or netlist missing");
    return m;
}

std::vector<FmuVariable> fmu_variables(const CoSimulationInterface& interface) {
    std::vector<FmuVariable> out;
    auto add = [&](FmuVariableKind kind, std::size_t index, const std::string& name) {
        out.push_back({static_cast<unsigned>(out.size()), kind, index, name});
    };
    for (std::size_t i = 0; i < interface.parameters.size(); ++i) {
        const auto& p = interface.parameters[i];
        add(p.derived ? FmuVariableKind::calculated_parameter : FmuVariableKind::parameter, i, p.name);
    }
    for (std::size_t i = 0; i < interface.inputs.size(); ++i) add(FmuVariableKind::input, i, interface.inputs[i].element);
    for (std::size_t i = 0; i < interface.outputs.size(); ++i) add(FmuVariableKind::output, i, interface.outputs[i].name);
    std::set<std::string> seen;
    for (const auto& v : out) {
        if (!seen.insert(v.name).second)
            throw std::runtime_error(fmt::format("two FMU variables would both be named '{}' (a parameter, an input "
                                                 "or a .print column): rename one",
                                                 v.name));
    }
    return out;
}

}  // namespace gravelsim::api
