#pragma once
// Design optimisation of a netlist's .param values: minimise one .meas
// result subject to bounds and to limits on others, with NLopt's
// gradient-based methods fed by the exact sensitivities
// (gravelsim/driver/sensitivities.hpp). Deterministic: the same netlist and
// options give the same iterates.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gravelsim/driver/loaded_netlist.hpp"

namespace gravelsim::api {

struct VariedParameter {
    std::string name;
    double low = 0;
    double high = 0;
};

// MEAS <= bound (upper) or MEAS >= bound.
struct MeasurementLimit {
    std::string measurement;
    bool upper = true;
    double bound = 0;
};

enum class OptimizeMethod { slsqp, mma };

// One evaluation of the model: the point, every .meas result there, the
// objective and the largest constraint violation (0 when feasible).
struct OptimizeEvaluation {
    int index = 0;  // 1-based
    std::string objective_name;  // the measurement minimised
    std::vector<double> parameters;
    std::vector<Measured> measurements;
    double objective = 0;
    double violation = 0;
    double step = 0;  // scaled distance from the previous evaluation (bounds spanning 1)
};

struct OptimizeOptions {
    std::vector<VariedParameter> vary;
    std::string minimize;
    std::vector<MeasurementLimit> limits;
    RunOptions run;  // overrides of the other parameters, solver options, stop request
    OptimizeMethod method = OptimizeMethod::slsqp;
    int max_evaluations = 60;
    double relative_tolerance = 1e-6;  // on the parameters (scaled to their bounds) and the objective
    std::vector<double> start;  // the starting point, one per varied parameter; empty: the netlist's values
    // Called after every evaluation (progress lines).
    std::function<void(const OptimizeEvaluation&)> progress;
};

struct OptimizeResult {
    std::vector<std::string> parameter_names;
    std::vector<std::string> measurement_names;
    std::vector<OptimizeEvaluation> evaluations;
    OptimizeEvaluation best;   // the feasible evaluation with the lowest objective (else the least infeasible)
    bool converged = false;    // NLopt met its tolerances, at a feasible point
    std::string reason;        // why NLopt stopped
    std::vector<std::string> active;  // limits met within 1e-3 of their bound at the best point, as written
};

// Throws std::invalid_argument for bad options (unknown parameter or
// measurement, empty bounds, a start outside them is moved in),
// NetlistError and SimulationError as sensitivities() does.
OptimizeResult optimize(const LoadedNetlist& netlist, const OptimizeOptions& options);

// The trade-off between two measurements: minimise `first` with `second`
// held below each of `points` levels spread evenly between its value at
// first's optimum and its own minimum (the epsilon-constraint method).
struct ParetoPoint {
    double bound = 0;  // the level second was held below
    OptimizeResult result;
};
std::vector<ParetoPoint> pareto_front(const LoadedNetlist& netlist, const OptimizeOptions& options,
                                      const std::string& first, const std::string& second, int points);

}  // namespace gravelsim::api
