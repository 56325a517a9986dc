#pragma once
// `gravelsim sens NETLIST --wrt NAME[,NAME...] [--param ...] [-o FILE] [--waveforms FILE]`:
// the derivatives of the .meas results (and the .print columns, the .op
// quantities) with respect to top-level .param values (docs/sensitivities.md).
#include <CLI/CLI.hpp>

namespace gravelsim {

// As add_comfort_command: the callback runs during app.parse() and stores the exit code.
CLI::App* add_sens_command(CLI::App& app, int& exit_code);

}  // namespace gravelsim
