#include "fmu_instance.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "gravelsim/analysis/simulation_error.hpp"

namespace gravelsim::fmi {
namespace {

std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FmuError(fmt::format("cannot read {}", path.string()));
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// The importer's communication point and ours agree within rounding of a sum of steps.
bool same_time(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

}  // namespace

FmuInstance::FmuInstance(FmuLogger logger, bool logging, const std::string& guid,
                         const std::filesystem::path& resources)
    : logger_(std::move(logger)), logging_(logging), resources_(resources) {
    try {
        manifest_ = api::read_manifest(read_text(resources_ / "gravelsim-fmu.txt"));
    } catch (const std::runtime_error& e) {
        throw FmuError(fmt::format("this FMU's resources are not gravelsim's: {}", e.what()));
    }
    if (guid != manifest_.guid)
        throw FmuError(fmt::format("GUID {} does not match this FMU's {}: the modelDescription.xml read is not the "
                                   "one this binary was exported with",
                                   guid, manifest_.guid));
    try {
        netlist_ = api::LoadedNetlist::from_file(resources_ / manifest_.netlist, manifest_.parameters);
        interface_ = api::CoSimulation::describe(*netlist_, manifest_.inputs);
        variables_ = api::fmu_variables(interface_);
    } catch (const std::exception& e) {
        throw FmuError(fmt::format("the FMU's netlist does not load: {}", e.what()));
    }
    parameter_values_.assign(interface_.parameters.size(), std::nullopt);
    input_values_.assign(interface_.inputs.size(), std::nullopt);
    input_slopes_.assign(interface_.inputs.size(), std::nullopt);
}

void FmuInstance::log(bool error, const std::string& message) const {
    if (!logger_ || (!error && !logging_)) return;
    logger_(error, message);
}

// The C entry point names the call; this says why it is refused.
void FmuInstance::require(bool allowed) const {
    if (phase_ == Phase::failed)
        throw FmuError("the instance failed earlier; only a reset or freeing the instance may follow");
    if (!allowed) {
        const char* phase = phase_ == Phase::instantiated     ? "after instantiation, before initialization mode"
                            : phase_ == Phase::initialization ? "in initialization mode"
                            : phase_ == Phase::stepping       ? "after initialization"
                                                              : "after terminate";
        throw FmuError(fmt::format("not allowed {}", phase));
    }
}

const api::FmuVariable& FmuInstance::variable(std::uint32_t vr) const {
    if (vr >= variables_.size())
        throw FmuError(fmt::format("no variable has value reference {} (this FMU has {})", vr, variables_.size()));
    return variables_[vr];
}

void FmuInstance::setup_experiment(bool tolerance_defined, double tolerance, double start, bool stop_defined,
                                   double stop) {
    require(phase_ == Phase::instantiated);
    if (start != 0.0) throw FmuError(fmt::format("a gravelsim FMU starts at t = 0, not at {}", start));
    if (tolerance_defined) {
        if (!(tolerance > 0.0 && tolerance < 1.0)) throw FmuError(fmt::format("tolerance {} is not in (0, 1)", tolerance));
        tolerance_ = tolerance;
    }
    if (stop_defined) {
        if (!(stop > 0.0) || !std::isfinite(stop)) throw FmuError(fmt::format("stop time {} is not positive", stop));
        stop_time_ = stop;
    }
}

void FmuInstance::enter_initialization() {
    require(phase_ == Phase::instantiated);
    phase_ = Phase::initialization;
}

void FmuInstance::start() {
    api::CoSimulationSetup setup;
    for (std::size_t i = 0; i < parameter_values_.size(); ++i)
        if (parameter_values_[i])
            setup.parameters.push_back({interface_.parameters[i].name, fmt::format("{:.17g}", *parameter_values_[i])});
    setup.inputs = manifest_.inputs;
    setup.input_starts = input_values_;
    setup.tstop = stop_time_;
    if (tolerance_) setup.solver_options.emplace_back("reltol", *tolerance_);
    try {
        run_ = std::make_unique<api::CoSimulation>(*netlist_, setup);
    } catch (const std::exception& e) {
        throw FmuError(fmt::format("initialisation failed: {}", e.what()));
    }
}

void FmuInstance::exit_initialization() {
    require(phase_ == Phase::initialization);
    if (!run_) start();
    for (std::size_t i = 0; i < input_slopes_.size(); ++i)
        if (input_slopes_[i]) run_->set_input_slope(i, *input_slopes_[i]);
    phase_ = Phase::stepping;
}

void FmuInstance::terminate() {
    require(phase_ == Phase::stepping || phase_ == Phase::initialization);
    phase_ = Phase::terminated;
}

void FmuInstance::reset() {
    run_.reset();
    parameter_values_.assign(interface_.parameters.size(), std::nullopt);
    input_values_.assign(interface_.inputs.size(), std::nullopt);
    input_slopes_.assign(interface_.inputs.size(), std::nullopt);
    tolerance_.reset();
    stop_time_.reset();
    phase_ = Phase::instantiated;
}

double FmuInstance::time() const { return run_ ? run_->time() : 0.0; }

void FmuInstance::get_real(const std::uint32_t vr[], std::size_t n, double values[]) {
    require(true);
    for (std::size_t k = 0; k < n; ++k) {
        if (vr[k] == time_reference()) {
            values[k] = time();
            continue;
        }
        const api::FmuVariable& v = variable(vr[k]);
        switch (v.kind) {
        case api::FmuVariableKind::parameter:
            values[k] = run_ ? run_->parameters()[v.index]
                             : parameter_values_[v.index].value_or(interface_.parameters[v.index].value);
            break;
        case api::FmuVariableKind::calculated_parameter:
        case api::FmuVariableKind::output:
            // Known once the start is solved: in initialization mode that is now.
            if (!run_) {
                if (phase_ != Phase::initialization)
                    throw FmuError(fmt::format("'{}' is computed in initialization mode; enter it first", v.name));
                start();
            }
            values[k] = v.kind == api::FmuVariableKind::output ? run_->outputs()[v.index] : run_->parameters()[v.index];
            break;
        case api::FmuVariableKind::input:
            values[k] = run_ ? run_->input(v.index) : input_values_[v.index].value_or(interface_.inputs[v.index].start);
            break;
        }
    }
}

void FmuInstance::set_real(const std::uint32_t vr[], std::size_t n, const double values[]) {
    require(phase_ != Phase::terminated);
    for (std::size_t k = 0; k < n; ++k) {
        const api::FmuVariable& v = variable(vr[k]);
        if (!std::isfinite(values[k])) throw FmuError(fmt::format("'{}' set to {}, not a finite number", v.name, values[k]));
        switch (v.kind) {
        case api::FmuVariableKind::parameter:
            if (phase_ == Phase::stepping) {
                if (!interface_.parameters[v.index].tunable)
                    throw FmuError(fmt::format("parameter '{}' is fixed (another value would change the network's "
                                               "structure): set it before initialization ends",
                                               v.name));
                set_tunable(v.index, values[k]);
            } else {
                parameter_values_[v.index] = values[k];
                run_.reset();  // a start solved for other values is stale
            }
            break;
        case api::FmuVariableKind::input:
            if (phase_ == Phase::stepping) {
                run_->set_input(v.index, values[k]);
            } else {
                input_values_[v.index] = values[k];
                run_.reset();
            }
            break;
        case api::FmuVariableKind::calculated_parameter:
        case api::FmuVariableKind::output:
            throw FmuError(fmt::format("'{}' is computed by the FMU and cannot be set", v.name));
        }
    }
}

// Between steps: the run resumes from the state reached with the new value.
void FmuInstance::set_tunable(std::size_t index, double value) {
    // Masters set their inputs' tables, tunable parameters among them, at
    // every point: the same value again is no change and costs no restart.
    if (run_->parameters()[index] == value) return;
    try {
        run_->set_parameter(index, value);
    } catch (const std::invalid_argument& e) {
        throw FmuError(e.what());
    } catch (const api::NetlistError& e) {
        throw FmuError(fmt::format("parameter '{}' = {:.17g} is refused by the netlist: {}",
                                   interface_.parameters[index].name, value, e.what()));
    } catch (const SimulationError& e) {
        phase_ = Phase::failed;
        throw FmuError(fmt::format("the run cannot go on with parameter '{}' = {:.17g}: {}",
                                   interface_.parameters[index].name, value, e.what()));
    }
    parameter_values_[index] = value;
}

void FmuInstance::set_input_derivatives(const std::uint32_t vr[], std::size_t n, const std::int32_t order[],
                                        const double values[]) {
    require(phase_ == Phase::stepping || phase_ == Phase::initialization);
    for (std::size_t k = 0; k < n; ++k) {
        const api::FmuVariable& v = variable(vr[k]);
        if (v.kind != api::FmuVariableKind::input) throw FmuError(fmt::format("'{}' is not an input", v.name));
        if (order[k] != 1)
            throw FmuError(fmt::format("'{}': derivative of order {} given; this FMU interpolates inputs linearly "
                                       "(order 1 only)",
                                       v.name, order[k]));
        if (!std::isfinite(values[k]))
            throw FmuError(fmt::format("'{}' given the derivative {}, not a finite number", v.name, values[k]));
        if (phase_ == Phase::stepping) run_->set_input_slope(v.index, values[k]);
        else input_slopes_[v.index] = values[k];
    }
}

void FmuInstance::do_step(double current, double h) {
    require(phase_ == Phase::stepping);
    if (!same_time(current, run_->time()))
        throw FmuError(fmt::format("a step from t = {:.17g} s, but the FMU is at t = {:.17g} s (gravelsim FMUs "
                                   "cannot go back without a saved state)",
                                   current, run_->time()));
    try {
        run_->step(h);
    } catch (const std::invalid_argument& e) {
        throw FmuError(e.what());
    } catch (const SimulationError& e) {
        phase_ = Phase::failed;
        throw FmuError(e.what());
    }
}

}  // namespace gravelsim::fmi
