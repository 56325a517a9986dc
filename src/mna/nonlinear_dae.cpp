#include "gravelsim/mna/nonlinear_dae.hpp"

#include <algorithm>
#include <map>
#include <cmath>

#include <fmt/format.h>

namespace gravelsim {
namespace {

std::vector<std::pair<Unknown, Unknown>> declared_entries(const NonlinearLoad& load) {
    std::vector<std::pair<Unknown, Unknown>> entries;
    load.jacobian_pattern(entries);
    return entries;
}

std::vector<std::pair<Unknown, Unknown>> declared_charges(const NonlinearLoad& load) {
    std::vector<std::pair<Unknown, Unknown>> entries;
    load.charge_pattern(entries);
    return entries;
}

// What the frequency terms add at omega = 0: a delay line at rest, where
// u(t - tau) = u(t) (the DC operating point's entries beyond G).
std::vector<FrequencyTerms::Entry> at_rest_entries(const MnaSystem& system) {
    std::vector<FrequencyTerms::Entry> entries;
    for (const auto& e : system.circuit().elements())
        if (const FrequencyTerms* terms = e->frequency_terms()) terms->ac_entries(0.0, entries);
    return entries;
}

// G with explicit zeros wherever a nonlinear element writes dF/dx or dQ/dx,
// so one pattern serves G + dF/dx + cj (C + dQ/dx).
LinearDae with_nonlinear_pattern(const MnaSystem& system) {
    std::vector<MatrixEntry> g;
    std::vector<MatrixEntry> c;
    const LinearDae& linear = system.dae();
    for (std::size_t j = 0; j < linear.size(); ++j) {
        for (int s = linear.column_starts()[j]; s < linear.column_starts()[j + 1]; ++s) {
            const auto slot = static_cast<std::size_t>(s);
            const int row = linear.row_indices()[slot];
            g.push_back({row, static_cast<int>(j), linear.g_values()[slot]});
            if (linear.c_values()[slot] != 0.0) c.push_back({row, static_cast<int>(j), linear.c_values()[slot]});
        }
    }
    for (const auto& entry : at_rest_entries(system))
        if (entry.row != ground && entry.col != ground) g.push_back({entry.row, entry.col, 0.0});
    for (const Element* e : system.nonlinear_elements()) {
        for (const auto& [row, col] : declared_entries(*e->nonlinear()))
            if (row != ground && col != ground) g.push_back({row, col, 0.0});
        for (const auto& [row, col] : declared_charges(*e->nonlinear()))
            if (row != ground && col != ground) g.push_back({row, col, 0.0});
    }
    return LinearDae(linear.size(), g, c);
}

}  // namespace

NonlinearDae::NonlinearDae(const MnaSystem& system) : system_(system), pattern_(with_nonlinear_pattern(system)) {
    auto slot_of = [&](int row, int col) {
        const auto& starts = pattern_.column_starts();
        const auto& rows = pattern_.row_indices();
        auto begin = rows.begin() + starts[static_cast<std::size_t>(col)];
        auto end = rows.begin() + starts[static_cast<std::size_t>(col) + 1];
        return static_cast<int>(std::lower_bound(begin, end, row) - rows.begin());
    };
    // A delay line's DC entries (its frequency terms at omega = 0) live outside G.
    for (const auto& entry : at_rest_entries(system)) {
        if (entry.row == ground || entry.col == ground) continue;
        at_rest_.push_back({entry.row, entry.col, entry.value.real(), slot_of(entry.row, entry.col)});
    }
    differential_ = pattern_.differential();
    differential_rows_.assign(size(), false);
    for (std::size_t j = 0; j < size(); ++j)
        for (int s = column_starts()[j]; s < column_starts()[j + 1]; ++s)
            if (pattern_.c_values()[static_cast<std::size_t>(s)] != 0.0)
                differential_rows_[static_cast<std::size_t>(row_indices()[static_cast<std::size_t>(s)])] = true;
    for (const Element* e : system.nonlinear_elements()) {
        loads_.push_back(e->nonlinear());
        first_entry_.push_back(entry_slot_.size());
        for (const auto& [row, col] : declared_entries(*e->nonlinear())) {
            const bool grounded = row == ground || col == ground;
            entry_slot_.push_back(grounded ? -1 : slot_of(row, col));
            entry_.emplace_back(grounded ? -1 : row, grounded ? -1 : col);
        }
        first_charge_.push_back(charge_slot_.size());
        for (const auto& [row, col] : declared_charges(*e->nonlinear())) {
            const bool grounded = row == ground || col == ground;
            charge_slot_.push_back(grounded ? -1 : slot_of(row, col));
            charge_entry_.emplace_back(grounded ? -1 : row, grounded ? -1 : col);
            if (grounded) continue;
            differential_[static_cast<std::size_t>(col)] = 1.0;
            differential_rows_[static_cast<std::size_t>(row)] = true;
        }
    }
    first_entry_.push_back(entry_slot_.size());
    first_charge_.push_back(charge_slot_.size());
    has_charges_ = !charge_slot_.empty();
    reads_time_ = std::any_of(loads_.begin(), loads_.end(), [](const NonlinearLoad* load) { return load->reads_time(); });
    first_mode_.push_back(0);
    first_root_.push_back(0);
    for (const NonlinearLoad* load : loads_) {
        first_mode_.push_back(first_mode_.back() + load->mode_count());
        first_root_.push_back(first_root_.back() + load->root_count());
    }
    modes_.assign(first_mode_.back(), 0);
    for (std::size_t i = 0; i < loads_.size(); ++i)
        loads_[i]->initial_modes({modes_.data() + first_mode_[i], first_mode_[i + 1] - first_mode_[i]});
    group_batches();
    f_.assign(size(), 0.0);
    jacobian_.assign(entry_slot_.size(), 0.0);
    charge_jacobian_.assign(charge_slot_.size(), 0.0);
}

// Below this many members a batch saves nothing over one call each.
constexpr std::size_t min_batch = 8;

void NonlinearDae::group_batches() {
    std::map<std::string, std::vector<std::size_t>> by_signature;
    for (std::size_t i = 0; i < loads_.size(); ++i) {
        const bool alone = loads_[i]->mode_count() > 0 || first_charge_[i + 1] > first_charge_[i];
        std::string signature = alone ? std::string{} : loads_[i]->batch_signature();
        if (signature.empty()) {
            unbatched_.push_back(i);
            continue;
        }
        by_signature[std::move(signature)].push_back(i);
    }
    for (auto& [signature, members] : by_signature) {
        if (members.size() < min_batch) {
            unbatched_.insert(unbatched_.end(), members.begin(), members.end());
            continue;
        }
        std::vector<const NonlinearLoad*> same;
        for (std::size_t i : members) same.push_back(loads_[i]);
        auto batch = same.front()->make_batch(same);
        if (batch == nullptr) {
            unbatched_.insert(unbatched_.end(), members.begin(), members.end());
            continue;
        }
        batches_.push_back(std::move(batch));
    }
    std::sort(unbatched_.begin(), unbatched_.end());
}

void NonlinearDae::load(double t, std::span<const double> x, std::span<const double> xdot, bool operating_point,
                        bool with_jacobian, std::span<double> f_rate) {
    std::fill(f_.begin(), f_.end(), 0.0);
    if (!with_jacobian && (!has_charges_ || operating_point) && !batches_.empty()) {
        // F alone: the batches in one pass each, the rest one by one.
        for (const auto& batch : batches_) batch->add_f(t, x, f_);
        LoadPoint at{t, x, operating_point, operating_point ? std::span<const double>{} : xdot};
        for (std::size_t i : unbatched_) {
            at.modes = modes_of(i);
            LoadOutput out(f_);
            loads_[i]->load(at, out);
        }
        if (std::all_of(f_.begin(), f_.end(), [](double v) { return std::isfinite(v); })) return;
        // Not finite: the one-by-one loads below name the element.
        std::fill(f_.begin(), f_.end(), 0.0);
    }
    LoadPoint at{t, x, operating_point, operating_point ? std::span<const double>{} : xdot};
    // A transient residual needs the charges' slopes (dQ/dt = dQ/dx x'), a DC one does not.
    const bool charges = has_charges_ && !operating_point;
    for (std::size_t i = 0; i < loads_.size(); ++i) {
        at.modes = modes_of(i);
        std::span<double> entries(jacobian_.data() + first_entry_[i], first_entry_[i + 1] - first_entry_[i]);
        LoadOutput out = with_jacobian ? LoadOutput(f_, entries, f_rate) : LoadOutput(f_);
        if (charges || (with_jacobian && has_charges_))
            out.ask_charges({charge_jacobian_.data() + first_charge_[i], first_charge_[i + 1] - first_charge_[i]});
        loads_[i]->load(at, out);
    }
    const auto finite = [](double v) { return std::isfinite(v); };
    if (std::all_of(f_.begin(), f_.end(), finite) &&
        (!with_jacobian || std::all_of(jacobian_.begin(), jacobian_.end(), finite)) &&
        std::all_of(charge_jacobian_.begin(), charge_jacobian_.end(), finite))
        return;
    // Only on failure: load each element alone to name the one that went non-finite.
    std::vector<double> own(size());
    std::vector<double> own_entries(jacobian_.size()), own_charges(charge_jacobian_.size());
    for (std::size_t i = 0; i < loads_.size(); ++i) {
        at.modes = modes_of(i);
        std::fill(own.begin(), own.end(), 0.0);
        std::span<double> entries(own_entries.data() + first_entry_[i], first_entry_[i + 1] - first_entry_[i]);
        std::span<double> charge(own_charges.data() + first_charge_[i], first_charge_[i + 1] - first_charge_[i]);
        LoadOutput out(own, entries);
        out.ask_charges(charge);
        loads_[i]->load(at, out);
        if (std::all_of(own.begin(), own.end(), finite) && std::all_of(entries.begin(), entries.end(), finite) &&
            std::all_of(charge.begin(), charge.end(), finite)) {
            continue;
        }
        const Element& e = *system_.nonlinear_elements()[i];
        throw NonlinearNetworkError(fmt::format("{} '{}' (line {}): its value or derivative is not finite at t = {:g}",
                                          e.kind(), e.name(), e.loc().line, t));
    }
    throw NonlinearNetworkError(fmt::format("the nonlinear elements' sum is not finite at t = {:g}", t));
}

void NonlinearDae::residual(const SourceContext& ctx, std::span<const double> x, std::span<const double> xdot,
                            std::span<double> r, double scale, bool with_jacobian) {
    load(ctx.t, x, xdot, ctx.operating_point || xdot.empty(), with_jacobian);
    loaded_at_rest_ = ctx.operating_point;
    SourceContext with_history = ctx;
    if (with_history.history == nullptr && !ctx.operating_point) with_history.history = history_;
    system_.sources(with_history, r);
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = scale * r[i] - f_[i];
    if (ctx.operating_point) {
        for (const AtRest& e : at_rest_) r[static_cast<std::size_t>(e.row)] -= e.value * x[static_cast<std::size_t>(e.col)];
    }
    if (xdot.empty()) {
        std::vector<double> zero(size(), 0.0);
        pattern_.residual_from(x, zero, r);
        return;
    }
    pattern_.residual_from(x, xdot, r);
    if (ctx.operating_point) return;
    for (std::size_t k = 0; k < charge_entry_.size(); ++k) {
        const auto [row, col] = charge_entry_[k];
        if (row >= 0) r[static_cast<std::size_t>(row)] += charge_jacobian_[k] * xdot[static_cast<std::size_t>(col)];
    }
}

void NonlinearDae::jacobian(double cj, std::span<double> values) const {
    jacobian_values(cj, values);
    if (!loaded_at_rest_) return;
    for (const AtRest& e : at_rest_) values[static_cast<std::size_t>(e.slot)] += e.value;
}

void NonlinearDae::jacobian_values(double cj, std::span<double> values) const {
    const auto& g = pattern_.g_values();
    const auto& c = pattern_.c_values();
    for (std::size_t s = 0; s < values.size(); ++s) values[s] = g[s] + cj * c[s];
    for (std::size_t k = 0; k < entry_slot_.size(); ++k) {
        if (entry_slot_[k] >= 0) values[static_cast<std::size_t>(entry_slot_[k])] += jacobian_[k];
    }
    if (cj == 0.0) return;
    for (std::size_t k = 0; k < charge_slot_.size(); ++k) {
        if (charge_slot_[k] >= 0) values[static_cast<std::size_t>(charge_slot_[k])] += cj * charge_jacobian_[k];
    }
}

void NonlinearDae::residual_rate(double t, std::span<const double> x, std::span<double> out) {
    SourceContext ctx;
    ctx.t = t;
    ctx.derivative = 1;
    ctx.history = history_;
    system_.sources(ctx, out);
    std::vector<double> f_rate(size(), 0.0);
    load(t, x, {}, false, true, f_rate);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = f_rate[i] - out[i];
}

void NonlinearDae::element_rate(double t, std::span<const double> x, std::span<double> out) {
    std::fill(out.begin(), out.end(), 0.0);
    load(t, x, {}, false, true, out);
}

void NonlinearDae::limit_update(std::span<const double> x_old, std::span<double> x_new) const {
    for (const NonlinearLoad* load : loads_) load->limit_update(x_old, x_new);
}

LinearDae NonlinearDae::linearised(double t, std::span<const double> x) {
    // With the Jacobian, the charges' slopes at x come too: the small-signal capacitances.
    load(t, x, {}, true, true);
    // Without the delay lines' DC entries: AC adds their e^{-j omega tau} itself.
    std::vector<double> values(nonzeros());
    jacobian_values(0.0, values);
    std::vector<double> capacitance(pattern_.c_values());
    for (std::size_t k = 0; k < charge_slot_.size(); ++k)
        if (charge_slot_[k] >= 0) capacitance[static_cast<std::size_t>(charge_slot_[k])] += charge_jacobian_[k];
    std::vector<MatrixEntry> g;
    std::vector<MatrixEntry> c;
    for (std::size_t j = 0; j < size(); ++j) {
        for (int s = column_starts()[j]; s < column_starts()[j + 1]; ++s) {
            const auto slot = static_cast<std::size_t>(s);
            const int row = row_indices()[slot];
            g.push_back({row, static_cast<int>(j), values[slot]});
            if (capacitance[slot] != 0.0) c.push_back({row, static_cast<int>(j), capacitance[slot]});
        }
    }
    return LinearDae(size(), g, c);
}

void NonlinearDae::roots(double t, std::span<const double> x, std::span<double> g) const {
    LoadPoint at{t, x, false};
    for (std::size_t i = 0; i < loads_.size(); ++i) {
        if (loads_[i]->root_count() == 0) continue;
        at.modes = modes_of(i);
        loads_[i]->roots(at, g.subspan(first_root_[i], first_root_[i + 1] - first_root_[i]));
    }
}

const Element& NonlinearDae::root_owner(std::size_t k) const {
    const auto after = std::upper_bound(first_root_.begin(), first_root_.end(), k);
    const auto i = static_cast<std::size_t>(after - first_root_.begin()) - 1;
    return *system_.nonlinear_elements()[std::min(i, loads_.size() - 1)];
}

void NonlinearDae::initial_guess(std::span<double> x) const {
    for (const NonlinearLoad* load : loads_) load->initial_guess(x);
}

bool NonlinearDae::slide(std::size_t k, double t, std::span<const double> x) {
    const auto after = std::upper_bound(first_root_.begin(), first_root_.end(), k);
    const auto i = static_cast<std::size_t>(after - first_root_.begin()) - 1;
    if (i >= loads_.size() || loads_[i]->mode_count() == 0) return false;
    LoadPoint at{t, x, false};
    at.modes = modes_of(i);
    std::vector<int> modes(at.modes.begin(), at.modes.end());
    if (!loads_[i]->slide(k - first_root_[i], at, modes)) return false;
    std::copy(modes.begin(), modes.end(), modes_.begin() + static_cast<std::ptrdiff_t>(first_mode_[i]));
    return true;
}

bool NonlinearDae::cross_roots(std::span<const int> found, double t, std::span<const double> x) {
    bool changed = false;
    LoadPoint at{t, x, false};
    for (std::size_t i = 0; i < loads_.size(); ++i) {
        std::span<int> modes(modes_.data() + first_mode_[i], first_mode_[i + 1] - first_mode_[i]);
        for (std::size_t k = first_root_[i]; k < first_root_[i + 1]; ++k) {
            if (found[k] == 0) continue;
            // A load without modes roots where its equations stop being
            // smooth: a restart where its law jumps there (a comparison in a
            // B expression); a kink (a tyre lifting off) is only located,
            // IDAS's error test steps across it with its history intact
            // (the lift-off car of tools/bench took a fifth more steps, and
            // was less accurate, restarted at every kink).
            if (modes.empty()) {
                changed = changed || loads_[i]->may_jump_at_roots();
                continue;
            }
            const std::vector<int> before(modes.begin(), modes.end());
            at.modes = before;
            loads_[i]->cross_root_at(at, k - first_root_[i], found[k], modes);
            changed = changed || !std::equal(before.begin(), before.end(), modes.begin()) ||
                      loads_[i]->restarts_at(k - first_root_[i]);
        }
    }
    return changed;
}

std::optional<std::vector<Unknown>> NonlinearDae::root_reads() const {
    std::vector<Unknown> all;
    for (const NonlinearLoad* load : loads_) {
        if (load->root_count() == 0) continue;
        auto reads = load->root_reads();
        if (!reads) return std::nullopt;
        all.insert(all.end(), reads->begin(), reads->end());
    }
    return all;
}

bool NonlinearDae::settle_modes(double t, std::span<const double> x) {
    return update_modes(t, x, &NonlinearLoad::settle_modes);
}

bool NonlinearDae::hold_relations(double t, std::span<const double> x) {
    return update_modes(t, x, &NonlinearLoad::hold_relations);
}

// Each element changes a copy of its modes, so that its law reads the modes
// it had (LoadPoint::modes) while it writes the new ones.
bool NonlinearDae::update_modes(double t, std::span<const double> x, ModeUpdate update) {
    bool changed = false;
    LoadPoint at{t, x, false};
    std::vector<int> modes;
    for (std::size_t i = 0; i < loads_.size(); ++i) {
        if (loads_[i]->mode_count() == 0) continue;
        at.modes = modes_of(i);
        modes.assign(at.modes.begin(), at.modes.end());
        if (!((*loads_[i]).*update)(at, modes)) continue;
        std::copy(modes.begin(), modes.end(), modes_.begin() + static_cast<std::ptrdiff_t>(first_mode_[i]));
        changed = true;
    }
    return changed;
}

}  // namespace gravelsim
