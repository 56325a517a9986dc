#pragma once
// Forward sensitivities of a linear network's transient and operating point
// with respect to its parameters, as extra unknowns of the network itself.
//
// For F(z, z', t; p) = G(p) z + C(p) z' - b(t; p) = 0 the scaled
// sensitivity s = pbar dz/dp obeys G s + C s' = pbar (db/dp - dG/dp z -
// dC/dp z'): the same matrices driven by the base solution. Appending s for
// each parameter to the network's unknowns gives one block lower-triangular
// linear DAE that the ordinary analyses solve unchanged: its operating point
// is the DC sensitivity, its consistent start the sensitivities' start, and
// its index reduction, tolerances and error control cover s as they cover z.
//
// The derivatives of the stamps come from the elaborator itself: the
// netlist elaborated at p + j h pbar (j = -2, -1, 1, 2) and combined by
// Richardson's fourth-order central difference, per matrix entry and per
// source term. The stamps are smooth functions of p (k, 1/R, k A sin(2 pi
// v t / lambda)), so with h = 1e-5 the truncation error is below 1e-15 of
// a stamp and the rounding about 1e-11: the equations are those of the
// exact derivative to that precision; the integrator then solves them to
// its tolerances.
#include <array>
#include <complex>
#include <memory>
#include <optional>
#include <unordered_map>
#include <utility>
#include <span>
#include <string>
#include <vector>

#include "gravelsim/circuit/circuit.hpp"
#include "gravelsim/circuit/delayed_signals.hpp"
#include "gravelsim/circuit/measurement.hpp"

namespace gravelsim {

// The relative steps of the four elaborations and their combination.
inline constexpr double sensitivity_step = 1e-5;
inline constexpr std::array<int, 4> sensitivity_offsets{-2, -1, 1, 2};
// pbar df/dp from f at p + offsets[j] * sensitivity_step * pbar.
[[nodiscard]] inline double richardson(const std::array<double, 4>& f) {
    return (8.0 * (f[2] - f[1]) - (f[3] - f[0])) / (12.0 * sensitivity_step);
}

// The accepted past of a delay line of perturbed elaboration j, to first
// order: the base line's history of its sensed signal plus j h times the
// history of that signal along s_k (kept by the line's DelayedSensitivity).
// Its lines' sources, currents and probes then read what they would read
// in a run at the perturbed parameter.
class PerturbedHistory final : public DelayedSignals {
public:
    // For each perturbed line: the base line and its sensitivity's recorder.
    using Owners = std::unordered_map<const Element*, std::pair<const Element*, const Element*>>;
    PerturbedHistory(const DelayedSignals* real, const Owners* owners, double h) : real_(real), owners_(owners), h_(h) {}
    [[nodiscard]] double value(const Element& owner, double t) const override {
        const auto& [line, sensitivity] = owners_->at(&owner);
        return real_->value(*line, t) + h_ * real_->value(*sensitivity, t);
    }
    [[nodiscard]] double rate(const Element& owner, double t) const override {
        const auto& [line, sensitivity] = owners_->at(&owner);
        return real_->rate(*line, t) + h_ * real_->rate(*sensitivity, t);
    }

private:
    const DelayedSignals* real_;
    const Owners* owners_;
    double h_;
};

// One parameter: its value, its scale pbar (|p|, or 1 for p = 0) and the
// netlist elaborated at the four perturbed values.
struct PerturbedFamily {
    std::string parameter;
    double value = 0;
    double scale = 1;
    std::array<std::unique_ptr<Circuit>, 4> circuits;
};

// Adds the sensitivity unknowns and equations of each family to `base`.
// Throws SimulationError, naming the element or parameter, where the
// network is one this method does not cover: nonlinear elements, delay
// lines, an IC= that depends on the parameter, a parameter that changes
// the network's structure.
class SensitivityNetwork {
public:
    SensitivityNetwork(Circuit& base, std::vector<PerturbedFamily> families);
    SensitivityNetwork(const SensitivityNetwork&) = delete;
    SensitivityNetwork& operator=(const SensitivityNetwork&) = delete;

    [[nodiscard]] std::size_t base_size() const { return n_; }
    [[nodiscard]] std::size_t parameter_count() const { return families_.size(); }
    [[nodiscard]] const PerturbedFamily& family(std::size_t k) const { return families_[k]; }
    // The first unknown of parameter k's scaled sensitivities.
    [[nodiscard]] std::size_t offset(std::size_t k) const { return n_ * (k + 1); }

    // The solution of the network elaborated at p_k + offsets[j] h pbar_k,
    // to first order: z + offsets[j] h s_k (and so for z' and the integrals).
    // The view's storage is reused by the next call.
    [[nodiscard]] SolutionView perturbed_view(const SolutionView& s, std::size_t k, std::size_t j) const;

    // The same for the phasors of an AC solution.
    [[nodiscard]] std::span<const std::complex<double>> perturbed_phasors(std::span<const std::complex<double>> x,
                                                                        std::size_t k, std::size_t j) const;

    // The delay-line owners of family k's perturbed elaborations (PerturbedHistory).
    [[nodiscard]] const std::array<PerturbedHistory::Owners, 4>& delay_owners(std::size_t k) const {
        return *delay_owners_[k];
    }
    // ctx as perturbed elaboration j of family k reads it: its delay lines'
    // past perturbed; `storage` holds that past while the context is used.
    [[nodiscard]] SourceContext perturbed_context(const SourceContext& ctx, std::size_t k, std::size_t j,
                                                  std::optional<PerturbedHistory>& storage) const {
        SourceContext c = ctx;
        if (ctx.history != nullptr) {
            storage.emplace(ctx.history, &(*delay_owners_[k])[j], sensitivity_offsets[j] * sensitivity_step);
            c.history = &*storage;
        }
        return c;
    }

    // df/dp_k of a quantity that the perturbed circuit j computes from its
    // perturbed view and context: value(circuit, view, ctx).
    template <class Quantity>
    [[nodiscard]] double derivative(const SolutionView& s, const SourceContext& ctx, std::size_t k,
                                    Quantity&& value) const {
        std::array<double, 4> f{};
        for (std::size_t j = 0; j < 4; ++j) {
            std::optional<PerturbedHistory> past;
            f[j] = value(*families_[k].circuits[j], perturbed_view(s, k, j), perturbed_context(ctx, k, j, past));
        }
        return richardson(f) / families_[k].scale;
    }

    // The same for several quantities at once (each perturbed view built
    // once): values(circuit, view, f) writes the quantities into f, and
    // out[i] receives d(quantity i)/dp_k.
    template <class Quantities>
    void derivatives(const SolutionView& s, const SourceContext& ctx, std::size_t k, std::span<double> out,
                     Quantities&& values) const {
        const std::size_t count = out.size();
        scratch_.resize(4 * count);
        for (std::size_t j = 0; j < 4; ++j) {
            std::optional<PerturbedHistory> past;
            values(*families_[k].circuits[j], perturbed_view(s, k, j), perturbed_context(ctx, k, j, past),
                   std::span<double>(scratch_).subspan(j * count, count));
        }
        for (std::size_t i = 0; i < count; ++i)
            out[i] = richardson({scratch_[i], scratch_[count + i], scratch_[2 * count + i], scratch_[3 * count + i]}) /
                     families_[k].scale;
    }

private:
    std::size_t n_;
    std::size_t base_integrals_;
    std::vector<PerturbedFamily> families_;
    std::vector<std::unique_ptr<std::array<PerturbedHistory::Owners, 4>>> delay_owners_;
    mutable std::vector<double> x_, xdot_, integrals_, scratch_;
    mutable std::vector<std::complex<double>> phasors_;
};

// The measurements of the base network and their derivatives, recorded
// along the transient: each perturbed circuit's recorder sees its
// perturbed view, so a measurement's derivative is that of its definition
// (the located sample's for MAX, the inner product for RMS, the weighted
// signals for AW), PARAM= formulas included.
class SensitivityMeasurements {
public:
    SensitivityMeasurements(const Circuit& base, const SensitivityNetwork& network);
    void row(const SolutionView& s, const SourceContext& ctx);
    [[nodiscard]] bool needs_rates() const { return base_.needs_rates(); }
    struct Results {
        MeasurementRecorder::Outcomes values;
        std::vector<std::vector<double>> gradients;  // [measurement][parameter], NaN where one failed
    };
    [[nodiscard]] Results results() const;

private:
    const SensitivityNetwork& network_;
    MeasurementRecorder base_;
    std::vector<std::array<std::unique_ptr<MeasurementRecorder>, 4>> perturbed_;
};

}  // namespace gravelsim
