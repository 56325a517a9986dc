#pragma once
// `gravelsim optimize NETLIST --vary NAME=LO:HI ... --minimize MEAS [--subject-to 'MEAS<=VALUE' ...]`
// and `--pareto MEAS_A,MEAS_B --points N` (docs/sensitivities.md).
#include <CLI/CLI.hpp>

namespace gravelsim {

// As add_comfort_command: the callback runs during app.parse() and stores the exit code.
CLI::App* add_optimize_command(CLI::App& app, int& exit_code);

}  // namespace gravelsim
