#include "gravelsim/driver/cosimulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/analysis/transient.hpp"
#include "gravelsim/mna/mna_system.hpp"
#include "netlist_state.hpp"

namespace gravelsim::api {
namespace {

// The .print columns of the row the integrator hands over last.
class LatestRow final : public TransientSink {
public:
    explicit LatestRow(const Circuit& circuit) : circuit_(circuit), values_(circuit.outputs.size()) {}
    void row(const SolutionView& s, const SourceContext& ctx) override {
        for (std::size_t i = 0; i < values_.size(); ++i) values_[i] = circuit_.outputs[i].probe->value(s, ctx);
    }
    bool needs_rates() const override {
        return std::any_of(circuit_.outputs.begin(), circuit_.outputs.end(),
                           [](const OutputColumn& c) { return c.probe->needs_rates(); });
    }
    [[nodiscard]] const std::vector<double>& values() const { return values_; }

private:
    const Circuit& circuit_;
    std::vector<double> values_;
};

std::vector<ExternalInput> make_inputs(const std::vector<std::string>& names) {
    std::vector<ExternalInput> inputs;
    for (const auto& name : names) {
        std::string lower = name;
        std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
        inputs.push_back({lower, std::make_shared<ExternalSignal>()});
    }
    return inputs;
}

// A displacement input may differ from its own line by rounding (a master's
// value against value + slope * h), not more.
constexpr double displacement_jump_tolerance = 1e-9;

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

// A step that ends within rounding of the stop time ends on it.
constexpr double stop_slack = 1e-9;

}  // namespace

struct CoSimulation::Impl {
    detail::Elaborated elaborated;
    std::vector<ExternalInput> inputs;
    std::unique_ptr<MnaSystem> system;
    std::unique_ptr<LatestRow> latest;
    std::unique_ptr<SteppedTransient> transient;
    std::vector<std::string> output_names;
    std::vector<double> parameters;
    // What the master set for the next step, per input.
    std::vector<double> next_value, next_slope;
    // Inputs that drive a displacement source, which follows the input's
    // derivative alone (its velocity): a jump in value cannot be followed.
    std::vector<bool> follows_slope;
    double stop = 0;
};

CoSimulation::CoSimulation(const LoadedNetlist& netlist, const CoSimulationSetup& setup)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.inputs = make_inputs(setup.inputs);
    m.elaborated = detail::elaborate_with(*netlist.state_, setup.parameters, m.inputs);
    Circuit& circuit = *m.elaborated.circuit;
    if (!circuit.analysis.tran) throw SimulationError("co-simulation needs a .tran card (its stop time, step and options)");
    TranSpec& tran = *circuit.analysis.tran;
    if (setup.tstop) {
        if (!(*setup.tstop > 0.0) || !std::isfinite(*setup.tstop))
            throw std::invalid_argument(fmt::format("the stop time must be positive and finite, got {}", *setup.tstop));
        tran.tstop = *setup.tstop;
    }
    m.stop = tran.tstop;
    detail::apply_solver_options(setup.solver_options, circuit.analysis.options);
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
    if (circuit.outputs.empty()) circuit.add_every_signal_output();
    for (const auto& column : circuit.outputs) m.output_names.push_back(column.header);
    for (const auto& p : circuit.parameters) m.parameters.push_back(p.value);
    m.system = std::make_unique<MnaSystem>(circuit);
    m.latest = std::make_unique<LatestRow>(circuit);
    m.transient = start_stepped_transient(*m.system, circuit.analysis, *m.latest, !m.inputs.empty());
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
        const ExternalSignal& signal = *m.inputs[i].signal;
        const double jump = m.next_value[i] - signal.value(t);
        if (m.follows_slope[i] && std::abs(jump) > displacement_jump_tolerance * std::max(1.0, std::abs(m.next_value[i])))
            throw std::invalid_argument(fmt::format(
                "input '{}' drives a displacement source, which follows the input's derivative (its velocity), "
                "but jumps by {:.6g} m at t = {:.9g} s: give the input's derivative at every step "
                "(fmi2SetRealInputDerivatives), or drive a roadforce or a velocity source instead",
                m.inputs[i].element, jump, t));
    }
    for (std::size_t i = 0; i < m.inputs.size(); ++i) {
        ExternalSignal& signal = *m.inputs[i].signal;
        if (!continues(signal, t, h, m.next_value[i], m.next_slope[i])) changed = true;
        signal.set(t, m.next_value[i], m.next_slope[i]);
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
    for (const auto& p : circuit.parameters) out.parameters.push_back({p.name, p.value, p.derived});
    for (const auto& input : bound) out.inputs.push_back({input.element, input.signal->netlist_value()});
    if (circuit.outputs.empty()) circuit.add_every_signal_output();
    for (const auto& column : circuit.outputs) out.outputs.push_back(column.header);
    for (std::uint32_t f = 0; f < e.sources.file_count(); ++f) {
        const std::string& path = e.sources.path(f);
        if (!path.empty() && path.front() != '<') out.files.push_back(path);
    }
    out.files.insert(out.files.end(), circuit.data_files.begin(), circuit.data_files.end());
    out.tstop = circuit.analysis.tran->tstop;
    out.tstep = circuit.analysis.tran->tstep;
    out.reltol = circuit.analysis.options.reltol;
    return out;
}

}  // namespace gravelsim::api
