#pragma once
// A netlist's transient advanced one communication step at a time by a
// co-simulation master (the FMU runtime), with inputs the master sets and
// the .print columns as outputs: the same elaboration, integrator and
// probes as `gravelsim run`.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gravelsim/driver/loaded_netlist.hpp"

namespace gravelsim::api {

// What an FMU of the netlist declares, known without integrating.
struct CoSimulationInterface {
    // What a variable measures, for the modelDescription: its SI unit
    // ("N", "m/s2"; empty where none is known) and the comment on its card's
    // line (empty where there is none).
    struct Label {
        std::string unit;
        std::string description;
    };
    struct Parameter {
        std::string name;
        double value;  // the netlist's (or the load-time override's)
        bool derived;  // an expression of other parameters: a calculated parameter
        Label label;
        // Changing it between steps keeps the network's structure (only
        // values move), so the integration can restart from the state reached.
        bool tunable = false;
    };
    struct Input {
        std::string element;  // the independent source, lower-case and flattened
        double start;         // its value at t = 0 as the netlist writes it
        Label label;
    };
    struct Output {
        std::string name;  // the .print tran column, as the CSV names it
        Label label;
    };
    std::vector<Parameter> parameters;
    std::vector<Input> inputs;
    std::vector<Output> outputs;
    // Every file the netlist reads: itself first, its includes, its data files.
    std::vector<std::string> files;
    double tstop = 0;                  // .tran's
    double tstep = 0;
    double reltol = 0;
};

struct CoSimulationSetup {
    std::vector<Override> parameters;
    std::vector<std::string> inputs;  // element names, in the order of set_input's index
    // The inputs' values at t = 0 (the start is solved with them); the
    // netlist's own where not given.
    std::vector<std::optional<double>> input_starts;
    std::optional<double> tstop;      // the last time a step may reach; .tran's if not given
    std::vector<std::pair<std::string, double>> solver_options;  // as RunOptions::solver_options
};

class CoSimulation {
public:
    // Elaborates, solves the start (operating point or UIC) and evaluates
    // the outputs at t = 0. Throws NetlistError on bad parameters or inputs,
    // SimulationError when the start fails or the network cannot be
    // co-simulated (nonlinear elements, no states: not supported yet).
    CoSimulation(const LoadedNetlist& netlist, const CoSimulationSetup& setup);
    ~CoSimulation();
    CoSimulation(const CoSimulation&) = delete;
    CoSimulation& operator=(const CoSimulation&) = delete;

    [[nodiscard]] double time() const;
    [[nodiscard]] double stop_time() const;
    [[nodiscard]] const std::vector<std::string>& output_names() const;
    // The top-level .param values this run was elaborated with, in order.
    [[nodiscard]] const std::vector<double>& parameters() const;
    // The outputs at time().
    [[nodiscard]] std::span<const double> outputs() const;
    // An input from time() on: a value, held (its slope set to 0), then
    // optionally the slope of its linear interpolation (the master gives
    // the input's derivative). An input nobody sets again goes on along its
    // line; where it jumps or bends the integration restarts.
    void set_input(std::size_t index, double value);
    void set_input_slope(std::size_t index, double slope);
    [[nodiscard]] double input(std::size_t index) const;
    // A top-level .param's new value from time() on: the netlist is
    // elaborated again with it and the integration restarts from the state
    // reached (states carried, the rest made consistent). Throws
    // std::invalid_argument when the value would change the network's
    // structure (its unknowns, elements, outputs or .tran card), NetlistError
    // when the netlist refuses it.
    void set_parameter(std::size_t index, double value);
    // Integrates from time() to time() + h. Throws std::invalid_argument for
    // h <= 0 or a step past stop_time(), SimulationError when the integrator
    // fails (the time reached stays where it was).
    void step(double h);

    // What a netlist's FMU declares with these inputs (elaborated, not run).
    static CoSimulationInterface describe(const LoadedNetlist& netlist, const std::vector<std::string>& inputs);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gravelsim::api
