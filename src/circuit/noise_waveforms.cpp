// SPICE's transient noise sources TRNOISE (white noise, linear between
// samples) and TRRANDOM (a random value held for each interval), with
// ngspice's definitions, drawn from seeded streams so that a run is
// reproducible: sample k of a source is a pure function of (seed, source
// name, k). Values are therefore the same whatever order the integrator
// asks for them in, after restarts too, and a source added to a netlist
// leaves the others' draws unchanged.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "gravelsim/circuit/waveform.hpp"
#include "waveform_args.hpp"

namespace gravelsim {
namespace {

using namespace waveform_args;

// SplitMix64's finaliser: a bijection whose outputs pass BigCrush as a
// counter-based stream; the C++ engines would need state per sample.
std::uint64_t mix(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

std::uint64_t stream_key(const NoiseStream& stream) {
    std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a of the source's name
    for (unsigned char c : stream.source) h = (h ^ c) * 0x100000001b3ULL;
    return mix(mix(stream.seed) ^ h);
}

// The draws of one sample: a short sequence of uniforms in (0, 1).
class SampleDraws {
public:
    SampleDraws(std::uint64_t key, std::uint64_t index) : state_(mix(key ^ mix(index))) {}
    double uniform() {
        state_ += 0x9e3779b97f4a7c15ULL;
        return (static_cast<double>(mix(state_) >> 11) + 0.5) * 0x1.0p-53;
    }
    // Box-Muller: one standard normal from two uniforms.
    double normal() {
        const double r = std::sqrt(-2.0 * std::log(uniform()));
        return r * std::cos(2.0 * std::numbers::pi * uniform());
    }
    // Knuth's product of uniforms for a mean up to 30; a larger mean as a
    // sum of independent Poisson variables (exact, O(mean / 30) work).
    double poisson(double mean) {
        double count = 0.0;
        while (mean > 0.0) {
            const double part = std::min(mean, 30.0);
            const double limit = std::exp(-part);
            double product = uniform();
            while (product > limit) {
                count += 1.0;
                product *= uniform();
            }
            mean -= part;
        }
        return count;
    }

private:
    std::uint64_t state_;
};

// TRNOISE(NA NT): samples N(0, NA^2) at k NT for k >= 1, 0 at t = 0 (ngspice
// starts the noise from the operating point), linear between samples.
class WhiteNoiseWaveform final : public Waveform {
public:
    WhiteNoiseWaveform(const std::vector<double>& args, std::uint64_t key, double offset)
        : args_(args), na_(args[0]), nt_(args[1]), key_(key), offset_(offset) {}

    [[nodiscard]] double value(double t) const override {
        if (!active() || t <= 0.0) return offset_;
        const double k = std::floor(t / nt_);
        const double a = sample(k), b = sample(k + 1.0);
        return offset_ + a + (b - a) * (t / nt_ - k);
    }
    // Right-sided: on a sample time, the slope of the segment after it.
    [[nodiscard]] double derivative(double t) const override {
        if (!active() || t < 0.0) return 0.0;
        const double k = std::floor(t / nt_);
        return (sample(k + 1.0) - sample(k)) / nt_;
    }
    [[nodiscard]] double higher_derivative(double, int) const override { return 0.0; }
    [[nodiscard]] std::vector<double> breakpoints(double tstart, double tstop) const override {
        std::vector<double> times;
        if (!active()) return times;
        for (double k = std::ceil(std::max(tstart, 0.0) / nt_); k * nt_ <= tstop; k += 1.0) times.push_back(k * nt_);
        return times;
    }
    [[nodiscard]] double highest_frequency() const override { return active() ? 1.0 / nt_ : 0.0; }
    [[nodiscard]] std::string describe() const override { return describe_call("TRNOISE", args_); }

private:
    [[nodiscard]] bool active() const { return na_ != 0.0 && nt_ > 0.0; }
    [[nodiscard]] double sample(double k) const {
        if (k <= 0.0) return 0.0;
        return na_ * SampleDraws(key_, static_cast<std::uint64_t>(k)).normal();
    }
    std::vector<double> args_;
    double na_, nt_;
    std::uint64_t key_;
    double offset_;
};

// TRRANDOM(TYPE TS TD PARAM1 PARAM2): PARAM2 until TD, then for each
// interval (TD + k TS, TD + (k+1) TS] one draw plus PARAM2 (with TD = 0 from
// t = 0 on): 1 uniform in
// [-PARAM1, PARAM1], 2 Gaussian of deviation PARAM1, 3 exponential of mean
// PARAM1, 4 Poisson of mean PARAM1 (PARAM1 defaulting to 1).
class RandomValueWaveform final : public Waveform {
public:
    RandomValueWaveform(const std::vector<double>& args, std::uint64_t key, double offset)
        : args_(args), type_(static_cast<int>(args[0])), ts_(args[1]), td_(arg_or(args, 2, 0.0)),
          p1_(arg_or(args, 3, 1.0)), p2_(arg_or(args, 4, 0.0)), key_(key), offset_(offset) {}

    // A time within rounding of an interval's end (an output row at k TS
    // computed as k * tstep) belongs to the interval it ends, as the end itself.
    [[nodiscard]] double value(double t) const override {
        const double x = (t - td_) / ts_;
        double k = std::ceil(x - 1e-14 * std::max(1.0, x)) - 1.0;
        // With TD = 0 the first draw holds from the start on, the operating
        // point included (ngspice's t = 0 alone is PARAM2, then it jumps).
        if (td_ == 0.0) k = std::max(k, 0.0);
        if (!(k >= 0.0)) return offset_ + p2_;
        return offset_ + p2_ + draw(k);
    }
    [[nodiscard]] double derivative(double) const override { return 0.0; }
    [[nodiscard]] double higher_derivative(double, int) const override { return 0.0; }
    [[nodiscard]] std::vector<double> breakpoints(double tstart, double tstop) const override {
        std::vector<double> times;
        for (double k = std::max(td_ == 0.0 ? 1.0 : 0.0, std::ceil((tstart - td_) / ts_)); td_ + k * ts_ <= tstop;
             k += 1.0)
            times.push_back(td_ + k * ts_);
        return times;
    }
    [[nodiscard]] double highest_frequency() const override { return 1.0 / ts_; }
    [[nodiscard]] std::string describe() const override { return describe_call("TRRANDOM", args_); }

private:
    [[nodiscard]] double draw(double k) const {
        SampleDraws d(key_, static_cast<std::uint64_t>(std::max(k, 0.0)));
        switch (type_) {
            case 1: return p1_ * (2.0 * d.uniform() - 1.0);
            case 2: return p1_ * d.normal();
            case 3: return -p1_ * std::log(d.uniform());
            default: return d.poisson(p1_);
        }
    }
    std::vector<double> args_;
    int type_;
    double ts_, td_, p1_, p2_;
    std::uint64_t key_;
    double offset_;
};

// More samples than this in one run is a netlist mistake (NT far below the
// .tran step), and every sample time is a breakpoint.
constexpr double max_noise_samples = 5e7;

std::string check_samples(const char* name, double interval, double tstop) {
    if (interval > 0.0 && tstop > 0.0 && tstop / interval > max_noise_samples)
        return fmt::format("{} gives {:.3g} samples over the {:g} s of the .tran; at most {:.0e} are allowed (raise its "
                           "time step)",
                           name, tstop / interval, tstop, max_noise_samples);
    return {};
}

}  // namespace

std::string check_trnoise_args(const std::vector<double>& args) {
    if (auto problem = check_counts("TRNOISE", args, 2, 7, "NA NT NALPHA NAMP RTSAM RTSCAPT RTSEMT"); !problem.empty())
        return problem;
    if (auto problem = check_finite("TRNOISE", args); !problem.empty()) return problem;
    if (args[0] < 0) return fmt::format("TRNOISE NA (the noise's rms value) must not be negative, got {}", args[0]);
    if (args[1] < 0) return fmt::format("TRNOISE NT (the time between samples) must not be negative, got {}", args[1]);
    if (arg_or(args, 2, 0.0) != 0.0 || arg_or(args, 3, 0.0) != 0.0)
        return "TRNOISE 1/f noise (NALPHA, NAMP) is not supported; white noise (NA, NT) is";
    if (arg_or(args, 4, 0.0) != 0.0)
        return "TRNOISE random telegraph noise (RTSAM, RTSCAPT, RTSEMT) is not supported; white noise (NA, NT) is";
    return {};
}

std::string check_trrandom_args(const std::vector<double>& args) {
    if (auto problem = check_counts("TRRANDOM", args, 2, 5, "TYPE TS TD PARAM1 PARAM2"); !problem.empty())
        return problem;
    if (auto problem = check_finite("TRRANDOM", args); !problem.empty()) return problem;
    if (args[0] != 1 && args[0] != 2 && args[0] != 3 && args[0] != 4)
        return fmt::format("TRRANDOM TYPE must be 1 (uniform), 2 (Gaussian), 3 (exponential) or 4 (Poisson), got {}",
                           args[0]);
    if (!(args[1] > 0)) return fmt::format("TRRANDOM TS (how long each value holds) must be positive, got {}", args[1]);
    if (arg_or(args, 2, 0.0) < 0) return fmt::format("TRRANDOM TD must not be negative, got {}", args[2]);
    if (args[0] == 4 && arg_or(args, 3, 1.0) < 0)
        return fmt::format("TRRANDOM Poisson mean PARAM1 must not be negative, got {}", args[3]);
    if (args[0] == 4 && arg_or(args, 3, 1.0) > 1e6)
        return fmt::format("TRRANDOM Poisson mean PARAM1 is at most 1e6 here, got {:g}", args[3]);
    return {};
}

WaveformPtr make_trnoise(const std::vector<double>& args, const TranTiming& timing, const NoiseStream& stream,
                         double offset) {
    if (auto problem = check_trnoise_args(args); !problem.empty()) throw std::invalid_argument(problem);
    if (args[0] != 0.0)
        if (auto problem = check_samples("TRNOISE", args[1], timing.tstop); !problem.empty())
            throw std::invalid_argument(problem);
    return std::make_shared<WhiteNoiseWaveform>(args, stream_key(stream), offset);
}

WaveformPtr make_trrandom(const std::vector<double>& args, const TranTiming& timing, const NoiseStream& stream,
                          double offset) {
    if (auto problem = check_trrandom_args(args); !problem.empty()) throw std::invalid_argument(problem);
    if (auto problem = check_samples("TRRANDOM", args[1], timing.tstop); !problem.empty())
        throw std::invalid_argument(problem);
    return std::make_shared<RandomValueWaveform>(args, stream_key(stream), offset);
}

}  // namespace gravelsim
