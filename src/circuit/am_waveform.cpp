// SPICE's AM source function as ngspice 39 evaluates it, with its exact time
// derivatives of every order (index reduction differentiates the sources
// that fix a state).
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "gravelsim/circuit/waveform.hpp"
#include "waveform_args.hpp"

namespace gravelsim {
namespace {

using namespace waveform_args;

constexpr double two_pi = 2.0 * std::numbers::pi;

// AM(VA VO MF FC [TD [PHASEC [PHASES]]]): 0 until TD, then with tau = t - TD
// VA (VO + sin(2 pi MF tau + PHASES)) sin(2 pi FC tau + PHASES). Both sines
// take PHASES and PHASEC is unused: that is what ngspice 39 computes
// (measured against it to 5e-9 V for every phase combination), so a netlist
// gives the same waveform in both.
class AmWaveform final : public Waveform {
public:
    explicit AmWaveform(const std::vector<double>& args)
        : args_(args), va_(args[0]), vo_(args[1]), wm_(two_pi * args[2]), wc_(two_pi * args[3]),
          td_(arg_or(args, 4, 0.0)), phase_(arg_or(args, 6, 0.0) * std::numbers::pi / 180.0) {}

    [[nodiscard]] double value(double t) const override { return nth(t, 0); }
    [[nodiscard]] double derivative(double t) const override { return nth(t, 1); }
    [[nodiscard]] double higher_derivative(double t, int order) const override { return nth(t, order); }
    [[nodiscard]] std::vector<double> breakpoints(double tstart, double tstop) const override {
        std::vector<double> times{td_};
        keep_within(times, tstart, tstop);
        return times;
    }
    [[nodiscard]] double highest_frequency() const override { return (std::abs(wc_) + std::abs(wm_)) / two_pi; }
    [[nodiscard]] std::string describe() const override { return describe_call("AM", args_); }

private:
    // Leibniz's rule on the product of the envelope and the carrier;
    // right-sided at TD, as every waveform's derivatives are.
    [[nodiscard]] double nth(double t, int order) const {
        if (t < td_ || (order == 0 && t == td_)) return 0.0;
        const double tau = t - td_;
        auto sine_derivative = [&](double w, int k) {
            return std::pow(w, k) * std::sin(w * tau + phase_ + k * std::numbers::pi / 2);
        };
        double sum = 0.0, binomial = 1.0;
        for (int k = 0; k <= order; ++k) {
            const double envelope = (k == 0 ? vo_ : 0.0) + sine_derivative(wm_, k);
            sum += binomial * envelope * sine_derivative(wc_, order - k);
            binomial = binomial * (order - k) / (k + 1);
        }
        return va_ * sum;
    }

    std::vector<double> args_;
    double va_, vo_, wm_, wc_, td_, phase_;
};

}  // namespace

std::string check_am_args(const std::vector<double>& args) {
    if (auto problem = check_counts("AM", args, 4, 7, "VA VO MF FC TD PHASEC PHASES"); !problem.empty()) return problem;
    if (auto problem = check_finite("AM", args); !problem.empty()) return problem;
    if (arg_or(args, 4, 0.0) < 0) return fmt::format("AM TD must not be negative, got {}", args[4]);
    return {};
}

WaveformPtr make_am(const std::vector<double>& args) {
    if (auto problem = check_am_args(args); !problem.empty()) throw std::invalid_argument(problem);
    return std::make_shared<AmWaveform>(args);
}

}  // namespace gravelsim
