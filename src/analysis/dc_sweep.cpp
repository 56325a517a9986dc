// .dc: the DC operating point at every point of a source sweep, each solved
// by continuation from its neighbour's solution.
#include "gravelsim/analysis/dc_sweep.hpp"

#include <cfloat>
#include <cmath>

#include <fmt/format.h>

#include "gravelsim/analysis/operating_point.hpp"
#include "gravelsim/analysis/simulation_error.hpp"

namespace gravelsim {

std::vector<double> dc_sweep_values(const DcAxis& axis) {
    std::vector<double> values;
    const double direction = axis.step > 0 ? 1.0 : -1.0;
    for (double v = axis.start; (v - axis.stop) * direction <= DBL_EPSILON * 1e3; v += axis.step) {
        values.push_back(v);
        if (v + axis.step == v) break;  // a step below the value's resolution cannot advance
    }
    return values;
}

namespace {

const Element& swept_element(const MnaSystem& system, const DcAxis& axis) {
    const Element* e = system.circuit().find_element(axis.source);
    if (e == nullptr || e->source_waveform() == nullptr)
        throw SimulationError(fmt::format(".dc sweeps '{}', which is not an independent source of the network", axis.source));
    return *e;
}

std::string point_name(const DcSpec& spec, std::span<const double> at) {
    std::string text;
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
        text += fmt::format("{}{} = {:g}", text.empty() ? "" : ", ", spec.axes[a].source, at[a]);
    return text;
}

bool same_unknowns(const Circuit& a, const Circuit& b) {
    if (a.unknown_count() != b.unknown_count()) return false;
    for (std::size_t i = 0; i < a.unknown_count(); ++i)
        if (a.unknown_name(static_cast<Unknown>(i)) != b.unknown_name(static_cast<Unknown>(i))) return false;
    return true;
}

// The network at each point and its swept sources: the first network for
// source axes alone, one from `network_at` wherever a TEMP or PARAM value moves.
class DcNetworks {
public:
    DcNetworks(const MnaSystem& first, const DcSpec& spec, const DcNetworkAt& network_at)
        : spec_(spec), network_at_(network_at), current_(&first) {
        if (spec.reelaborates() && !network_at)
            throw SimulationError(".dc over TEMP or PARAM needs the netlist to elaborate at each point");
    }

    // The network at `at`; `guess` is dropped when the unknowns change.
    const MnaSystem& at(std::span<const double> at, std::vector<double>& guess) {
        if (spec_.reelaborates()) {
            std::vector<double> key;
            for (std::size_t a = 0; a < spec_.axes.size(); ++a)
                if (spec_.axes[a].kind != DcAxis::Kind::source) key.push_back(at[a]);
            if (!built_ || key != key_) {
                const MnaSystem& next = network_at_(at);
                if (!same_unknowns(current_->circuit(), next.circuit())) guess.clear();
                current_ = &next;
                key_ = std::move(key);
                built_ = true;
            }
        }
        swept_.clear();
        for (std::size_t a = 0; a < spec_.axes.size(); ++a)
            if (spec_.axes[a].kind == DcAxis::Kind::source) swept_.push_back({&swept_element(*current_, spec_.axes[a]), at[a]});
        return *current_;
    }

    [[nodiscard]] std::span<const SweptSource> swept() const { return swept_; }

private:
    const DcSpec& spec_;
    const DcNetworkAt& network_at_;
    const MnaSystem* current_;
    bool built_ = false;
    std::vector<double> key_;
    std::vector<SweptSource> swept_;
};

}  // namespace

void run_dc(const MnaSystem& system, const DcSpec& spec, DcSink& sink, const DcNetworkAt& network_at) {
    if (spec.axes.empty()) throw SimulationError(".dc has no axis to sweep");
    std::vector<std::vector<double>> values;
    for (const DcAxis& axis : spec.axes) values.push_back(dc_sweep_values(axis));
    DcNetworks networks(system, spec, network_at);
    std::vector<double> sweep(spec.axes.size(), 0.0);
    const std::size_t inner_count = values[0].size();
    const std::size_t outer_count = values.size() > 1 ? values[1].size() : 1;
    std::vector<double> first_of_last_row, last;
    for (std::size_t outer = 0; outer < outer_count; ++outer) {
        if (values.size() > 1) sweep[1] = values[1][outer];
        last = first_of_last_row;
        for (std::size_t inner = 0; inner < inner_count; ++inner) {
            sweep[0] = values[0][inner];
            const MnaSystem* here = nullptr;
            try {
                here = &networks.at(sweep, last);
                last = solve_swept_operating_point(*here, networks.swept(), std::move(last));
            } catch (const SimulationError& e) {
                throw SimulationError(fmt::format("at the .dc point {}: {}", point_name(spec, sweep), e.what()));
            }
            if (inner == 0) first_of_last_row = last;
            SourceContext ctx{0.0, nullptr, true};
            ctx.swept = networks.swept();
            sink.row(sweep, SolutionView{0.0, last, {}, {}}, ctx, *here);
        }
    }
}

}  // namespace gravelsim
