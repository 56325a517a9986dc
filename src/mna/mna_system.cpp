#include "gravelsim/mna/mna_system.hpp"

#include <algorithm>
#include <cmath>

namespace gravelsim {
namespace {

LinearDae stamped(const Circuit& circuit, std::vector<const Element*>& sourcing,
                  std::vector<const Element*>& nonlinear) {
    Stamper stamper;
    for (const auto& e : circuit.elements()) {
        e->stamp(stamper);
        if (e->has_sources()) sourcing.push_back(e.get());
        if (e->nonlinear() != nullptr) nonlinear.push_back(e.get());
    }
    return LinearDae(circuit.unknown_count(), stamper.g_entries(), stamper.c_entries());
}

}  // namespace

MnaSystem::MnaSystem(const Circuit& circuit) : circuit_(circuit), dae_(stamped(circuit, sourcing_, nonlinear_)) {}

void MnaSystem::sources(const SourceContext& ctx, std::span<double> b) const {
    std::fill(b.begin(), b.end(), 0.0);
    SourceVector vector(b);
    std::vector<double> weights;
    for (const Element* e : sourcing_) {
        const auto held = std::find_if(ctx.swept.begin(), ctx.swept.end(),
                                       [e](const SweptSource& s) { return s.source == e; });
        if (held == ctx.swept.end()) {
            e->add_sources(ctx, vector);
            continue;
        }
        // A swept source is constant at its point: its derivatives are zero.
        if (ctx.derivative != 0) continue;
        weights.assign(b.size(), 0.0);
        SourceVector unit(weights);
        e->add_source_weights(unit);
        for (std::size_t i = 0; i < b.size(); ++i) b[i] += held->value * weights[i];
    }
}

void MnaSystem::residual(const SourceContext& ctx, std::span<const double> x, std::span<const double> xdot,
                         std::span<double> r) const {
    sources(ctx, r);
    dae_.residual_from(x, xdot, r);
}

std::vector<double> MnaSystem::breakpoints(double tstart, double tstop) const {
    std::vector<double> all;
    for (const auto& e : circuit_.elements()) e->add_breakpoints(tstart, tstop, all);
    std::sort(all.begin(), all.end());
    const double merge = 1e-12 * std::max(std::abs(tstop), 1e-300);
    std::vector<double> unique;
    for (double t : all) {
        if (t <= tstart + merge || t >= tstop - merge) continue;
        if (!unique.empty() && t - unique.back() <= merge) continue;
        unique.push_back(t);
    }
    return unique;
}

}  // namespace gravelsim
