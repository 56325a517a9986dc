#include "gravelsim/driver/cosimulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/analysis/transient.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "netlist_state.hpp"
#include "running_measurements.hpp"
#include "variable_labels.hpp"

namespace gravelsim::api {
namespace {

// The .print columns of the row the integrator hands over last, then the
// running .meas statistics (kept by the co-simulation, so they outlive a
// re-elaborated network), and where the run stood there (a parameter's
// change resumes from it).
class LatestRow final : public TransientSink {
public:
    LatestRow(const Circuit& circuit, detail::RunningMeasurements& measurements)
        : circuit_(circuit), measurements_(measurements), values_(circuit.outputs.size() + measurements.size()) {}
    void row(const SolutionView& s, const SourceContext& ctx) override {
        const std::size_t columns = circuit_.outputs.size();
        for (std::size_t i = 0; i < columns; ++i) values_[i] = circuit_.outputs[i].probe->value(s, ctx);
        measurements_.row(circuit_.measurements, s, ctx);
        std::copy(measurements_.values().begin(), measurements_.values().end(), values_.begin() + columns);
        reached_.time = s.t;
        reached_.x.assign(s.x.begin(), s.x.end());
        reached_.integrals.assign(s.integrals.begin(), s.integrals.end());
    }
    bool needs_rates() const override {
        const auto rates = [](const ProbePtr& p) { return p->needs_rates(); };
        return std::any_of(circuit_.outputs.begin(), circuit_.outputs.end(),
                           [&](const OutputColumn& c) { return rates(c.probe); }) ||
               std::any_of(circuit_.measurements.begin(), circuit_.measurements.end(),
                           [&](const Measurement& m) { return detail::runs_as_output(m) && rates(m.signal); });
    }
    [[nodiscard]] const std::vector<double>& values() const { return values_; }
    [[nodiscard]] const ResumePoint& reached() const { return reached_; }

private:
    const Circuit& circuit_;
    detail::RunningMeasurements& measurements_;
    std::vector<double> values_;
    ResumePoint reached_;
};

// The output names: the .print columns, then the running measurements.
// Both are FMU variables, so a measurement may not take a column's name.
std::vector<std::string> output_names_of(const Circuit& circuit) {
    std::vector<std::string> names;
    for (const auto& column : circuit.outputs) names.push_back(column.header);
    for (std::size_t i : detail::running_measurement_indices(circuit.measurements)) {
        const Measurement& m = circuit.measurements[i];
        if (std::find(names.begin(), names.end(), m.name) != names.end())
            throw SimulationError(fmt::format("{}: .meas {} has the name of a .print tran column; an FMU needs its "
                                              "outputs named apart: rename one",
                                              m.where, m.name));
        names.push_back(m.name);
    }
    return names;
}

// What a parameter that only moves values leaves alone: the unknowns, the
// elements and their kinds, the columns and the .tran card.
std::string structure_of(const Circuit& circuit) {
    std::string out;
    for (std::size_t u = 0; u < circuit.unknown_count(); ++u) out += circuit.unknown_name(static_cast<Unknown>(u)) + '\n';
    for (const auto& e : circuit.elements()) out += fmt::format("{} {}\n", e->name(), e->kind());
    for (const auto& column : circuit.outputs) out += column.header + '\n';
    out += fmt::format("{} integrals\n", circuit.integrands.size());
    if (const auto& tran = circuit.analysis.tran)
        out += fmt::format("tran {:.17g} {:.17g} {:.17g} {:.17g} {}\n", tran->tstep, tran->tstop, tran->tstart,
                           tran->tmax.value_or(-1.0), tran->uic);
    return out;
}

bool has_delay_lines(const Circuit& circuit) {
    return std::any_of(circuit.elements().begin(), circuit.elements().end(),
                       [](const auto& e) { return e->delay_spec().has_value(); });
}

std::vector<ExternalInput> make_inputs(const std::vector<std::string>& names) {
    std::vector<ExternalInput> inputs;
    for (const auto& name : names) {
        std::string lower = name;
        std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
        inputs.push_back({lower, std::make_shared<ExternalSignal>()});
    }
    return inputs;
}

// Whether (value, slope) from t goes on along the signal's line, up to the
// rounding of a master's own sums (its table's value against value + slope
// h): then no restart is needed (a restart at every communication point
// costs low-order steps and accuracy).
bool continues(const ExternalSignal& signal, double t, double h, double value, double slope) {
    constexpr double rounding = 1e-12;
    const double scale = std::max({std::abs(value), std::abs(signal.value(t)), std::abs(slope) * h, 1e-300});
    return std::abs(value - signal.value(t)) <= rounding * scale &&
           std::abs(slope - signal.slope()) <= rounding * std::max(std::abs(slope), std::abs(signal.slope()));
}

// A displacement source drives its node's velocity, so its height cannot
// jump to a value the master set. It ramps instead from the height reached,
// `height`, to where the master's value and slope point at the step's end,
// value + slope h: the secant's slope. A held input (slope 0) is so reached
// one step late; with the input's true derivative the end is its
// first-order prediction, and the prediction's error is made up over the
// next step. A master whose value continues the height gets its own slope.
double ramped_slope(double height, double value, double slope, double h) {
    constexpr double rounding = 1e-12;
    const double gap = value - height;
    if (std::abs(gap) <= rounding * std::max({std::abs(value), std::abs(height), std::abs(slope) * h})) return slope;
    return slope + gap / h;
}

// A step that ends within rounding of the stop time ends on it.
constexpr double stop_slack = 1e-9;

}  // namespace

struct CoSimulation::Impl {
    detail::Elaborated elaborated;
    std::vector<ExternalInput> inputs;
    std::unique_ptr<MnaSystem> system;
    // Before `latest`, which refers to it.
    std::unique_ptr<detail::RunningMeasurements> measurements;
    std::unique_ptr<LatestRow> latest;
    std::unique_ptr<SteppedTransient> transient;
    std::vector<std::string> output_names;
    std::vector<double> parameters;
    // What the master set for the next step, per input.
    std::vector<double> next_value, next_slope;
    // Inputs that drive a displacement source, which follows the input's
    // derivative alone (its velocity): a value that moved is reached by a
    // ramp over the step instead of a jump (ramped_slope).
    std::vector<bool> follows_slope;
    // The parameters the run is elaborated with: the setup's, then those set since.
    std::vector<Override> overrides;
    std::string structure;
    double stop = 0;
    std::vector<std::pair<std::string, double>> solver_options;
    std::shared_ptr<const LoadedNetlist::State> netlist;
};

CoSimulation::CoSimulation(const LoadedNetlist& netlist, const CoSimulationSetup& setup)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.inputs = make_inputs(setup.inputs);
    m.elaborated = detail::elaborate_with(*netlist.state_, setup.parameters, m.inputs);
    Circuit& circuit = *m.elaborated.circuit;
    if (!circuit.analysis.tran) throw SimulationError("co-simulation needs a .tran card (its stop time, step and options)");
    if (circuit.outputs.empty()) circuit.add_every_signal_output();
    m.structure = structure_of(circuit);  // as the netlist has it, before the master's stop time
    TranSpec& tran = *circuit.analysis.tran;
    if (setup.tstop) {
        if (!(*setup.tstop > 0.0) || !std::isfinite(*setup.tstop))
            throw std::invalid_argument(fmt::format("the stop time must be positive and finite, got {}", *setup.tstop));
        tran.tstop = *setup.tstop;
    }
    m.stop = tran.tstop;
    detail::apply_solver_options(setup.solver_options, circuit.analysis.options);
    m.solver_options = setup.solver_options;
    for (std::size_t i = 0; i < m.inputs.size(); ++i) {
        if (i < setup.input_starts.size() && setup.input_starts[i]) {
            if (!std::isfinite(*setup.input_starts[i]))
                throw std::invalid_argument(fmt::format("input '{}' is not a finite number", m.inputs[i].element));
            m.inputs[i].signal->set(0.0, *setup.input_starts[i], 0.0);
        }
        m.next_value.push_back(m.inputs[i].signal->value(0.0));
        m.next_slope.push_back(0.0);
    }
    for (const auto& input : m.inputs) {
        bool displacement = false;
        for (const auto& e : circuit.elements())
            if (e->name() == input.element) displacement = std::string_view(e->kind()) == "displacement source";
        m.follows_slope.push_back(displacement);
    }
    m.output_names = output_names_of(circuit);
    for (const auto& p : circuit.parameters) m.parameters.push_back(p.value);
    m.system = std::make_unique<MnaSystem>(circuit);
    m.measurements = std::make_unique<detail::RunningMeasurements>(circuit.measurements);
    m.latest = std::make_unique<LatestRow>(circuit, *m.measurements);
    m.transient = start_stepped_transient(*m.system, circuit.analysis, *m.latest, !m.inputs.empty());
    m.overrides = setup.parameters;
    m.netlist = netlist.state_;
}

void CoSimulation::set_parameter(std::size_t index, double value) {
    Impl& m = *impl_;
    if (index >= m.parameters.size()) throw std::out_of_range(fmt::format("no parameter number {}", index));
    const std::string name = m.elaborated.circuit->parameters[index].name;
    if (!std::isfinite(value))
        throw std::invalid_argument(fmt::format("parameter '{}' set to {}, not a finite number", name, value));
    const double t = time();
    std::vector<Override> overrides = m.overrides;
    std::erase_if(overrides, [&](const Override& o) { return o.name == name; });
    overrides.push_back({name, fmt::format("{:.17g}", value)});
    // Elaboration binds the inputs afresh: they go on along the lines they
    // are on, whether the netlist takes the value or not.
    std::vector<std::pair<double, double>> lines;
    for (const auto& input : m.inputs) lines.emplace_back(input.signal->value(t), input.signal->slope());
    auto restore = [&] {
        for (std::size_t i = 0; i < m.inputs.size(); ++i) m.inputs[i].signal->set(t, lines[i].first, lines[i].second);
    };
    detail::Elaborated elaborated;
    try {
        elaborated = detail::elaborate_with(*m.netlist, overrides, m.inputs);
    } catch (...) {
        restore();
        throw;
    }
    restore();
    Circuit& circuit = *elaborated.circuit;
    if (circuit.outputs.empty()) circuit.add_every_signal_output();
    if (!circuit.analysis.tran || structure_of(circuit) != m.structure)
        throw std::invalid_argument(fmt::format("parameter '{}' = {:.17g} changes the network's structure (its "
                                                "unknowns, elements, columns or .tran card): it can be set only "
                                                "before initialisation ends",
                                                name, value));
    circuit.analysis.tran->tstop = m.stop;
    detail::apply_solver_options(m.solver_options, circuit.analysis.options);
    auto system = std::make_unique<MnaSystem>(circuit);
    // The measurements keep their record; the resumed start row replaces its last sample.
    auto latest = std::make_unique<LatestRow>(circuit, *m.measurements);
    auto transient = resume_stepped_transient(*system, circuit.analysis, *latest, !m.inputs.empty(), m.latest->reached());
    // The old run goes only once the new one stands.
    m.transient = std::move(transient);
    m.latest = std::move(latest);
    m.system = std::move(system);
    m.elaborated = std::move(elaborated);
    m.overrides = std::move(overrides);
    m.parameters.clear();
    for (const auto& p : circuit.parameters) m.parameters.push_back(p.value);
}

CoSimulation::~CoSimulation() = default;

double CoSimulation::time() const { return impl_->transient->time(); }
double CoSimulation::stop_time() const { return impl_->stop; }
const std::vector<std::string>& CoSimulation::output_names() const { return impl_->output_names; }
const std::vector<double>& CoSimulation::parameters() const { return impl_->parameters; }
std::span<const double> CoSimulation::outputs() const { return impl_->latest->values(); }

void CoSimulation::set_input(std::size_t index, double value) {
    Impl& m = *impl_;
    if (index >= m.inputs.size()) throw std::out_of_range(fmt::format("no input number {}", index));
    if (!std::isfinite(value))
        throw std::invalid_argument(fmt::format("input '{}' set to {}, not a finite number", m.inputs[index].element, value));
    m.next_value[index] = value;
    m.next_slope[index] = 0.0;
}

void CoSimulation::set_input_slope(std::size_t index, double slope) {
    Impl& m = *impl_;
    if (index >= m.inputs.size()) throw std::out_of_range(fmt::format("no input number {}", index));
    if (!std::isfinite(slope))
        throw std::invalid_argument(fmt::format("input '{}' given the derivative {}, not a finite number",
                                                m.inputs[index].element, slope));
    m.next_slope[index] = slope;
}

double CoSimulation::input(std::size_t index) const {
    if (index >= impl_->inputs.size()) throw std::out_of_range(fmt::format("no input number {}", index));
    return impl_->next_value[index];
}

void CoSimulation::step(double h) {
    Impl& m = *impl_;
    const double t = time();
    if (!(h > 0.0) || !std::isfinite(h))
        throw std::invalid_argument(fmt::format("the communication step must be positive and finite, got {}", h));
    double end = t + h;
    if (end > m.stop) {
        if (end > m.stop + stop_slack * std::max(m.stop, h))
            throw std::invalid_argument(fmt::format("a step from t = {:.9g} s by {:.9g} s ends past the stop time "
                                                    "{:.9g} s",
                                                    t, h, m.stop));
        end = m.stop;
    }
    // An input that goes on exactly along its line needs no restart.
    bool changed = false;
    for (std::size_t i = 0; i < m.inputs.size(); ++i) {
        ExternalSignal& signal = *m.inputs[i].signal;
        const double value = m.follows_slope[i] ? signal.value(t) : m.next_value[i];
        const double slope = m.follows_slope[i] ? ramped_slope(signal.value(t), m.next_value[i], m.next_slope[i], end - t)
                                                : m.next_slope[i];
        if (!continues(signal, t, end - t, value, slope)) changed = true;
        signal.set(t, value, slope);
    }
    if (changed) m.transient->sources_changed();
    m.transient->advance_to(end);
    for (std::size_t i = 0; i < m.inputs.size(); ++i) m.next_value[i] = m.inputs[i].signal->value(end);
}

CoSimulationInterface CoSimulation::describe(const LoadedNetlist& netlist, const std::vector<std::string>& inputs) {
    std::vector<ExternalInput> bound = make_inputs(inputs);
    detail::Elaborated e = detail::elaborate_with(*netlist.state_, {}, bound);
    Circuit& circuit = *e.circuit;
    if (!circuit.analysis.tran) throw SimulationError("an FMU needs a .tran card (its stop time, step and options)");
    CoSimulationInterface out;
    for (const auto& p : circuit.parameters)
        out.parameters.push_back({.name = p.name,
                                  .value = p.value,
                                  .derived = p.derived,
                                  .label = detail::parameter_label(circuit, e.sources, p)});
    for (const auto& input : bound) {
        const Element* source = circuit.find_element(input.element);
        out.inputs.push_back({.element = input.element,
                              .start = input.signal->netlist_value(),
                              .label = source ? detail::input_label(circuit, e.sources, *source) : detail::Label{}});
    }
    if (circuit.outputs.empty()) circuit.add_every_signal_output();
    for (const auto& column : circuit.outputs)
        out.outputs.push_back({.name = column.header, .label = detail::output_label(circuit, e.sources, column)});
    output_names_of(circuit);  // refuses a measurement named as a column
    for (std::size_t i : detail::running_measurement_indices(circuit.measurements))
        out.outputs.push_back({.name = circuit.measurements[i].name,
                               .label = detail::measurement_label(circuit, e.sources, circuit.measurements[i])});
    for (std::uint32_t f = 0; f < e.sources.file_count(); ++f) {
        const std::string& path = e.sources.path(f);
        if (!path.empty() && path.front() != '<') out.files.push_back(path);
    }
    out.files.insert(out.files.end(), circuit.data_files.begin(), circuit.data_files.end());
    // Tunable: a value a little off leaves the structure as it is. The
    // history of a delay line would not survive a restart, so none is then.
    const std::string structure = structure_of(circuit);
    for (auto& p : out.parameters) {
        if (p.derived || has_delay_lines(circuit)) continue;
        const double nudged = p.value * (1.0 + 1e-3) + 1e-3;
        try {
            detail::Elaborated other = detail::elaborate_with(*netlist.state_, {{p.name, fmt::format("{:.17g}", nudged)}},
                                                              make_inputs(inputs));
            if (other.circuit->analysis.tran) {
                if (other.circuit->outputs.empty()) other.circuit->add_every_signal_output();
                p.tunable = structure_of(*other.circuit) == structure;
            }
        } catch (const std::exception&) {
            p.tunable = false;  // the netlist refuses other values of it
        }
    }
    out.tstop = circuit.analysis.tran->tstop;
    out.tstep = circuit.analysis.tran->tstep;
    out.reltol = circuit.analysis.options.reltol;
    return out;
}

}  // namespace gravelsim::api
