#include "gravelsim/sensitivity/sensitivity_network.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <unordered_map>

#include <fmt/format.h>

#include "gravelsim/analysis/simulation_error.hpp"
#include "delayed_sensitivity.hpp"
#include "sensitivity_load.hpp"

namespace gravelsim {
namespace {

using Position = std::pair<Unknown, Unknown>;
using Coupling = std::map<Position, std::array<double, 4>>;

// The entries of each perturbed elaboration's G (or C), by position, so
// that entries equal in all four cancel exactly.
void collect(Coupling& into, std::size_t j, const std::vector<MatrixEntry>& entries) {
    for (const auto& m : entries) into[{m.row, m.col}][j] += m.value;
}

// Whether an element's source terms move with the parameter: compared with
// the base element's at sixteen instants spread over the run (an offset
// that no source period shares), at the operating point, in their first
// time derivative, and in their breakpoints (which a delay or a PWL time
// moves while the values between them may not show it). Most sources (a
// road of 200 cosines among them) do not depend on a stiffness, and their
// differences would cost four evaluations each per residual.
bool sources_differ(const Element& base, const Element& perturbed, std::size_t size, double tstop) {
    if (base.highest_frequency() != perturbed.highest_frequency()) return true;
    std::vector<double> a, b;
    base.add_breakpoints(0.0, tstop, a);
    perturbed.add_breakpoints(0.0, tstop, b);
    if (a != b) return true;
    std::vector<double> va(size), vb(size);
    auto differ = [&](const SourceContext& ctx) {
        std::fill(va.begin(), va.end(), 0.0);
        std::fill(vb.begin(), vb.end(), 0.0);
        SourceVector sa(va), sb(vb);
        base.add_sources(ctx, sa);
        perturbed.add_sources(ctx, sb);
        return va != vb;
    };
    if (differ(SourceContext{0.0, nullptr, true})) return true;
    for (int i = 0; i < 16; ++i) {
        const double t = tstop * (i + 0.3183098861837907) / 16.0;
        for (int order = 0; order <= 1; ++order)
            if (differ(SourceContext{t, nullptr, false, order})) return true;
    }
    return false;
}

// The small-signal part of the sensitivity equations: the elements' own
// frequency-domain entries (a resistor's ac= value) on s_k's rows and
// columns, their derivatives coupling s_k to z, and the derivatives of the
// AC source phasors.
class AcSensitivityTerms final : public FrequencyTerms {
public:
    AcSensitivityTerms(std::vector<const FrequencyTerms*> own, std::array<std::vector<const FrequencyTerms*>, 4> perturbed,
                       Unknown offset, std::size_t size)
        : own_(std::move(own)), perturbed_(std::move(perturbed)), offset_(offset), size_(size) {}

    void ac_entries(double omega, std::vector<Entry>& out) const override {
        entries(out, [omega](const FrequencyTerms& t, std::vector<Entry>& to) { t.ac_entries(omega, to); });
    }
    void small_signal_entries(std::vector<Entry>& out) const override {
        entries(out, [](const FrequencyTerms& t, std::vector<Entry>& to) { t.small_signal_entries(to); });
    }
    void add_ac_sources(double omega, std::span<Complex> b) const override {
        std::array<std::vector<Complex>, 4> phasors;
        for (std::size_t j = 0; j < 4; ++j) {
            phasors[j].assign(size_, Complex{});
            for (const FrequencyTerms* t : perturbed_[j]) t->add_ac_sources(omega, phasors[j]);
        }
        for (std::size_t r = 0; r < size_; ++r) {
            const Complex d = richardson_complex({phasors[0][r], phasors[1][r], phasors[2][r], phasors[3][r]});
            if (d != Complex{}) b[r + static_cast<std::size_t>(offset_)] += d;
        }
    }

private:
    static Complex richardson_complex(const std::array<Complex, 4>& f) {
        return {richardson({f[0].real(), f[1].real(), f[2].real(), f[3].real()}),
                richardson({f[0].imag(), f[1].imag(), f[2].imag(), f[3].imag()})};
    }
    template <class Collect>
    void entries(std::vector<Entry>& out, Collect&& collect) const {
        std::vector<Entry> own;
        for (const FrequencyTerms* t : own_) collect(*t, own);
        for (const auto& e : own)
            out.push_back({shifted(e.row), shifted(e.col), e.value});
        std::map<Position, std::array<Complex, 4>> coupling;
        for (std::size_t j = 0; j < 4; ++j) {
            std::vector<Entry> perturbed;
            for (const FrequencyTerms* t : perturbed_[j]) collect(*t, perturbed);
            for (const auto& e : perturbed) coupling[{e.row, e.col}][j] += e.value;
        }
        for (const auto& [at, f] : coupling)
            if (const Complex d = richardson_complex(f); d != Complex{} && at.first != ground && at.second != ground)
                out.push_back({at.first + offset_, at.second, d});
    }
    [[nodiscard]] Unknown shifted(Unknown u) const { return u == ground ? ground : u + offset_; }

    std::vector<const FrequencyTerms*> own_;
    std::array<std::vector<const FrequencyTerms*>, 4> perturbed_;
    Unknown offset_;
    std::size_t size_;
};

// The equations of parameter k's scaled sensitivity s_k: the base network's
// stamps on s_k's unknowns, the stamps' derivatives coupling them to z, and
// the sources' derivatives on the right.
class SensitivityBlock final : public Element {
public:
    // `size`: the network's own unknowns (base has more by now: the
    // sensitivities of this parameter and of those before it).
    SensitivityBlock(std::string name, const Circuit& base, std::size_t base_elements, std::size_t size,
                     std::size_t offset, const PerturbedFamily& family,
                     const std::array<PerturbedHistory::Owners, 4>* owners)
        : Element(std::move(name), {}), offset_(static_cast<Unknown>(offset)), size_(size), owners_(owners) {
        Stamper own;
        for (std::size_t e = 0; e < base_elements; ++e) base.elements()[e]->stamp(own);
        own_g_ = own.g_entries();
        own_c_ = own.c_entries();
        Coupling g, c;
        const double tstop = base.analysis.tran ? base.analysis.tran->tstop : 1.0;
        std::vector<bool> moving(base_elements, false);
        // Delay lines always: they read s_k's history as well as z's.
        for (std::size_t e = 0; e < base_elements; ++e)
            if (base.elements()[e]->delay_spec()) moving[e] = true;
        for (std::size_t j = 0; j < 4; ++j) {
            const auto& elements = family.circuits[j]->elements();
            for (std::size_t e = 0; e < base_elements; ++e)
                if (elements[e]->has_sources() &&
                    sources_differ(*base.elements()[e], *elements[e], size, tstop))
                    moving[e] = true;
        }
        for (std::size_t j = 0; j < 4; ++j) {
            Stamper perturbed;
            const auto& elements = family.circuits[j]->elements();
            for (std::size_t e = 0; e < elements.size(); ++e) {
                elements[e]->stamp(perturbed);
                if (moving[e]) sourcing_[j].push_back(elements[e].get());
            }
            collect(g, j, perturbed.g_entries());
            collect(c, j, perturbed.c_entries());
        }
        auto derivatives = [](const Coupling& from, std::vector<MatrixEntry>& to) {
            for (const auto& [at, f] : from)
                if (double d = richardson(f); d != 0.0) to.push_back({at.first, at.second, d});
        };
        derivatives(g, dg_);
        derivatives(c, dc_);
        std::vector<const FrequencyTerms*> own_terms;
        std::array<std::vector<const FrequencyTerms*>, 4> perturbed_terms;
        for (std::size_t e = 0; e < base_elements; ++e)
            if (const FrequencyTerms* t = base.elements()[e]->frequency_terms()) own_terms.push_back(t);
        for (std::size_t j = 0; j < 4; ++j)
            for (const auto& e : family.circuits[j]->elements())
                if (const FrequencyTerms* t = e->frequency_terms()) perturbed_terms[j].push_back(t);
        std::vector<const NonlinearLoad*> loads;
        std::array<std::vector<const NonlinearLoad*>, 4> perturbed_loads;
        for (std::size_t e = 0; e < base_elements; ++e) {
            const NonlinearLoad* load = base.elements()[e]->nonlinear();
            if (load == nullptr) continue;
            loads.push_back(load);
            for (std::size_t j = 0; j < 4; ++j) perturbed_loads[j].push_back(family.circuits[j]->elements()[e]->nonlinear());
        }
        if (!loads.empty())
            load_ = std::make_unique<SensitivityLoad>(std::move(loads), std::move(perturbed_loads), offset_, size_);
        if (!own_terms.empty() || std::any_of(perturbed_terms.begin(), perturbed_terms.end(),
                                              [](const auto& t) { return !t.empty(); }))
            ac_terms_ =
                std::make_unique<AcSensitivityTerms>(std::move(own_terms), std::move(perturbed_terms), offset_, size_);
        for (auto& b : scratch_) b.assign(size_, 0.0);
    }

    const char* kind() const override { return "sensitivity equations"; }
    void stamp(Stamper& stamper) const override {
        for (const auto& m : own_g_) stamper.add_g(m.row + offset_, m.col + offset_, m.value);
        for (const auto& m : own_c_) stamper.add_c(m.row + offset_, m.col + offset_, m.value);
        // Row of s_k, column of z: d(G z + C z')/dp scaled.
        for (const auto& m : dg_) stamper.add_g(m.row + offset_, m.col, m.value);
        for (const auto& m : dc_) stamper.add_c(m.row + offset_, m.col, m.value);
    }
    bool has_sources() const override {
        for (const auto& s : sourcing_)
            if (!s.empty()) return true;
        return false;
    }
    void add_sources(const SourceContext& ctx, SourceVector& b) const override {
        for (std::size_t j = 0; j < 4; ++j) {
            std::fill(scratch_[j].begin(), scratch_[j].end(), 0.0);
            SourceVector v(scratch_[j]);
            SourceContext perturbed = ctx;
            std::optional<PerturbedHistory> past;
            if (ctx.history != nullptr) {
                past.emplace(ctx.history, &(*owners_)[j], sensitivity_offsets[j] * sensitivity_step);
                perturbed.history = &*past;
            }
            for (const Element* e : sourcing_[j]) e->add_sources(perturbed, v);
        }
        for (std::size_t r = 0; r < size_; ++r) {
            const double d = richardson({scratch_[0][r], scratch_[1][r], scratch_[2][r], scratch_[3][r]});
            if (d != 0.0) b.add(static_cast<Unknown>(r) + offset_, d);
        }
    }
    const FrequencyTerms* frequency_terms() const override { return ac_terms_.get(); }
    const NonlinearLoad* nonlinear() const override { return load_.get(); }
    void describe_topology(TopologyGraph&) const override {}
    std::optional<double> current(const SolutionView&, const SourceContext&) const override { return std::nullopt; }
    bool has_through_current() const override { return false; }
    std::pair<Unknown, Unknown> terminals() const override { return {ground, ground}; }

private:
    Unknown offset_;
    std::size_t size_ = 0;
    std::vector<MatrixEntry> own_g_, own_c_, dg_, dc_;
    std::array<std::vector<const Element*>, 4> sourcing_;
    const std::array<PerturbedHistory::Owners, 4>* owners_;
    std::unique_ptr<AcSensitivityTerms> ac_terms_;
    std::unique_ptr<SensitivityLoad> load_;
    // Per-run scratch: one network is integrated by one thread.
    mutable std::array<std::vector<double>, 4> scratch_;
};

// The running integral of an integrand's sensitivity (x(node)'s).
class SensitivityIntegrand final : public Probe {
public:
    SensitivityIntegrand(const SensitivityNetwork& network, std::size_t k, std::size_t q)
        : network_(network), k_(k), q_(q) {}
    double value(const SolutionView& s, const SourceContext& ctx) const override {
        const double scale = network_.family(k_).scale;
        return scale * network_.derivative(s, ctx, k_, [&](const Circuit& c, const SolutionView& view,
                                                            const SourceContext& perturbed) {
            return c.integrands[q_]->value(view, perturbed);
        });
    }
    bool needs_rates() const override { return network_.family(k_).circuits[0]->integrands[q_]->needs_rates(); }

private:
    const SensitivityNetwork& network_;
    std::size_t k_, q_;
};

std::string sensitivity_label(const std::string& unknown, const std::string& parameter) {
    return fmt::format("d({})/d({})", unknown, parameter);
}

void require_same_structure(const Circuit& base, const PerturbedFamily& family) {
    for (const auto& c : family.circuits) {
        bool same = c->unknown_count() == base.unknown_count() && c->elements().size() == base.elements().size() &&
                    c->integrands.size() == base.integrands.size() && c->outputs.size() == base.outputs.size() &&
                    c->measurements.size() == base.measurements.size();
        for (std::size_t u = 0; same && u < base.unknown_count(); ++u)
            same = c->unknown_name(static_cast<Unknown>(u)) == base.unknown_name(static_cast<Unknown>(u));
        for (std::size_t e = 0; same && e < base.elements().size(); ++e)
            same = c->elements()[e]->name() == base.elements()[e]->name();
        if (!same)
            throw SimulationError(fmt::format(
                "changing parameter '{}' changes the network's structure (its unknowns or elements), so it has no "
                "derivative here",
                family.parameter));
    }
}

void require_supported(const Circuit& base) {
    for (const auto& e : base.elements()) {
        if (const NonlinearLoad* load = e->nonlinear()) {
            std::vector<std::pair<Unknown, Unknown>> charges;
            load->charge_pattern(charges);
            if (!charges.empty())
                throw SimulationError(fmt::format(
                    "{} '{}' has nonlinear charges: sensitivities through them are not computed, for now", e->kind(),
                    e->name()));
            if (load->may_jump_at_roots())
                throw SimulationError(fmt::format(
                    "{} '{}' may jump where its law switches (a damped contact, a switch, a comparison or ?: in a "
                    "law): the sensitivities would jump there too, which is not computed, for now",
                    e->kind(), e->name()));
        }
    }
}

// A delay line's perturbed copies read the base line's history, which holds
// only where they sense the same signal (a sensed damper's force b v moves
// with b).
void require_fixed_senses(const Circuit& base, const PerturbedFamily& family) {
    for (std::size_t e = 0; e < base.elements().size(); ++e) {
        const auto spec = base.elements()[e]->delay_spec();
        if (!spec) continue;
        for (const auto& c : family.circuits) {
            const auto other = c->elements()[e]->delay_spec();
            const bool same = other && other->sense->terms == spec->sense->terms &&
                              other->sense->source_gain == spec->sense->source_gain &&
                              (other->sense->source == nullptr) == (spec->sense->source == nullptr);
            if (!same)
                throw SimulationError(fmt::format(
                    "{} '{}' senses a signal that changes with parameter '{}': its sensitivity is not computed, for now",
                    base.elements()[e]->kind(), base.elements()[e]->name(), family.parameter));
        }
    }
}

// Under UIC the IC= values start the states; the sensitivities start at 0,
// which holds only where no IC= moves with the parameter.
void require_fixed_initial_charges(const Circuit& base, const PerturbedFamily& family) {
    if (!base.analysis.tran || !base.analysis.tran->uic) return;
    const std::vector<double> zero(base.unknown_count(), 0.0);
    auto charges = [&](const Circuit& c) {
        std::vector<double> q(c.unknown_count(), 0.0);
        for (const auto& e : c.elements()) e->add_initial_charge(zero, q);
        return q;
    };
    const auto reference = charges(base);
    for (const auto& c : family.circuits)
        if (charges(*c) != reference)
            throw SimulationError(fmt::format(
                "an IC= depends on parameter '{}': sensitivities with UIC start from fixed initial conditions only",
                family.parameter));
}

}  // namespace

SensitivityNetwork::SensitivityNetwork(Circuit& base, std::vector<PerturbedFamily> families)
    : n_(base.unknown_count()), base_integrals_(base.integrands.size()), families_(std::move(families)) {
    require_supported(base);
    // airtime(): the integral of a 0/1 contact state moves only with the
    // instants it switches, which its integrand's derivative (0) does not see.
    for (const auto& q : base.integrands)
        if (q->may_jump())
            throw SimulationError(
                "an integral of a quantity that jumps (airtime(), or x() of an expression with a comparison) has "
                "no sensitivity computed here: its derivative lives in the instants it switches, for now");
    for (const auto& family : families_) {
        require_same_structure(base, family);
        require_fixed_initial_charges(base, family);
        require_fixed_senses(base, family);
    }
    const std::size_t base_elements = base.elements().size();
    base.error_tested_unknowns = n_;
    for (std::size_t k = 0; k < families_.size(); ++k) {
        const std::string& p = families_[k].parameter;
        for (std::size_t u = 0; u < n_; ++u) {
            const std::string& label = base.unknown_name(static_cast<Unknown>(u));
            // A node's sensitivity is a node (the voltage tolerance applies), a branch's a branch.
            if (base.is_node(static_cast<Unknown>(u))) base.node(fmt::format("~d({})/d({})", label, p));
            else base.add_branch(sensitivity_label(label, p));
        }
        auto& owners = *delay_owners_.emplace_back(std::make_unique<std::array<PerturbedHistory::Owners, 4>>());
        for (std::size_t e = 0; e < base_elements; ++e) {
            const Element& line = *base.elements()[e];
            const auto spec = line.delay_spec();
            if (!spec) continue;
            auto recorder = std::make_unique<DelayedSensitivity>(fmt::format("~{}.d({})", line.name(), p), line,
                                                                 *spec->sense, spec->delay,
                                                                 static_cast<Unknown>(offset(k)));
            for (std::size_t j = 0; j < 4; ++j)
                owners[j][families_[k].circuits[j]->elements()[e].get()] = {&line, recorder.get()};
            base.add_element(std::move(recorder));
        }
        base.add_element(std::make_unique<SensitivityBlock>(fmt::format("~sensitivity({})", p), base, base_elements,
                                                            n_, offset(k), families_[k], &owners));
        for (std::size_t q = 0; q < base_integrals_; ++q) {
            // x(node)'s integrand v(node): its sensitivity is that of the node, s_k's unknown.
            if (auto v = base.integrands[q]->voltage_terminals()) {
                auto shifted = [&](Unknown u) { return u == ground ? ground : u + static_cast<Unknown>(offset(k)); };
                base.integrands.push_back(std::make_unique<VoltageProbe>(shifted(v->first), shifted(v->second)));
            } else {
                base.integrands.push_back(std::make_unique<SensitivityIntegrand>(*this, k, q));
            }
        }
    }
    x_.resize(n_);
    xdot_.resize(n_);
    integrals_.resize(base_integrals_);
}

SolutionView SensitivityNetwork::perturbed_view(const SolutionView& s, std::size_t k, std::size_t j) const {
    const double h = sensitivity_offsets[j] * sensitivity_step;
    const std::size_t at = offset(k);
    for (std::size_t u = 0; u < n_; ++u) x_[u] = s.x[u] + h * s.x[at + u];
    SolutionView view{s.t, x_, {}, {}};
    if (!s.xdot.empty()) {
        for (std::size_t u = 0; u < n_; ++u) xdot_[u] = s.xdot[u] + h * s.xdot[at + u];
        view.xdot = xdot_;
    }
    if (!s.integrals.empty()) {
        const std::size_t first = base_integrals_ * (k + 1);
        for (std::size_t q = 0; q < base_integrals_; ++q)
            integrals_[q] = s.integral(q) + h * s.integral(first + q);
        view.integrals = integrals_;
    }
    return view;
}

std::span<const std::complex<double>> SensitivityNetwork::perturbed_phasors(std::span<const std::complex<double>> x,
                                                                           std::size_t k, std::size_t j) const {
    const double h = sensitivity_offsets[j] * sensitivity_step;
    const std::size_t at = offset(k);
    phasors_.resize(n_);
    for (std::size_t u = 0; u < n_; ++u) phasors_[u] = x[u] + h * x[at + u];
    return phasors_;
}

SensitivityMeasurements::SensitivityMeasurements(const Circuit& base, const SensitivityNetwork& network)
    : network_(network), base_(base.measurements) {
    for (const auto& m : base.measurements) {
        bool jumps = m.signal && m.signal->may_jump();
        for (const auto& p : m.more_signals) jumps = jumps || (p && p->may_jump());
        if (jumps)
            throw SimulationError(fmt::format(
                "{}: .meas {} reads a quantity that jumps (contact(), a comparison or ?: in an expression): its "
                "derivative is not computed, for now",
                m.where, m.name));
    }
    for (std::size_t k = 0; k < network.parameter_count(); ++k) {
        auto& recorders = perturbed_.emplace_back();
        for (std::size_t j = 0; j < 4; ++j)
            recorders[j] = std::make_unique<MeasurementRecorder>(network.family(k).circuits[j]->measurements);
    }
}

void SensitivityMeasurements::row(const SolutionView& s, const SourceContext& ctx) {
    base_.row(s, ctx);
    for (std::size_t k = 0; k < perturbed_.size(); ++k)
        for (std::size_t j = 0; j < 4; ++j) {
            std::optional<PerturbedHistory> past;
            perturbed_[k][j]->row(network_.perturbed_view(s, k, j), network_.perturbed_context(ctx, k, j, past));
        }
}

SensitivityMeasurements::Results SensitivityMeasurements::results() const {
    Results r;
    r.values = base_.outcomes();
    std::vector<std::array<std::vector<double>, 4>> perturbed(perturbed_.size());
    for (std::size_t k = 0; k < perturbed_.size(); ++k)
        for (std::size_t j = 0; j < 4; ++j) perturbed[k][j] = perturbed_[k][j]->results();
    r.gradients.assign(r.values.values.size(), std::vector<double>(perturbed_.size(), std::nan("")));
    for (std::size_t m = 0; m < r.values.values.size(); ++m)
        for (std::size_t k = 0; k < perturbed_.size(); ++k) {
            const auto& p = perturbed[k];
            r.gradients[m][k] =
                richardson({p[0][m], p[1][m], p[2][m], p[3][m]}) / network_.family(k).scale;
        }
    return r;
}

}  // namespace gravelsim
