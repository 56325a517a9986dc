#pragma once
// `gravelsim fmu NETLIST -o car.fmu [--input ELEMENT ...] [--param NAME=VALUE ...]`:
// the netlist as an FMI 2.0 Co-Simulation FMU (docs/fmi.md).
#include <CLI/CLI.hpp>

namespace gravelsim {

// As add_comfort_command: the callback runs during app.parse() and stores the exit code.
CLI::App* add_fmu_command(CLI::App& app, int& exit_code);

}  // namespace gravelsim
