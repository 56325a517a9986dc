// ISO 8608 roads synthesised once by inverse FFT and then sampled: one path,
// or two parallel paths with the isotropic model's coherence.
//
// The realisation is a sum of cosines at every multiple k/length of the
// fundamental in [n_min, n_max] (bin k covering [(k - 1/2), (k + 1/2)]/length,
// clipped to the band, with the exact power of that part: the variance is
// the band's ∫ Gd dn to rounding). Evaluating such a sum directly costs one
// cosine per bin per call; here the heights and slopes are computed once on
// a grid by inverse FFTs and then interpolated, so a call costs the same
// whatever the length (hence the resolution) of the spectrum. The FFTs run
// on the first sample (deferred_road.hpp), not when the card is read.
#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <sstream>
#include <stdexcept>

#include "gravelsim/road/sampled_road.hpp"
#include "deferred_road.hpp"
#include "inverse_fft.hpp"
#include "iso8608_detail.hpp"

namespace gravelsim {
namespace {

using road_detail::two_pi;
using Spectrum = std::vector<std::complex<double>>;

// The grid: a power of two of samples over one period, at least 16 per
// shortest wavelength. Quintic Hermite pieces are then within 1e-7 of the
// amplitude of the highest cosine (their error goes as (2 pi h / L)^6 / 46080);
// so many samples are for the smoothness of the third derivative, whose
// jumps at the samples go as (2 pi h / L)^2 and cost an integrator steps.
std::size_t grid_size(const Iso8608Spec& spec) {
    const double wanted = 16.0 * spec.n_max * spec.length;
    if (wanted > 0x1p28) {
        std::ostringstream out;
        out.precision(15);
        out << "ISO 8608 road length " << spec.length << " m at nmax " << spec.n_max
            << " cycles/m needs more than 2^28 samples; shorten length=";
        throw std::invalid_argument(out.str());
    }
    std::size_t n = 16;
    while (static_cast<double>(n) < wanted) n <<= 1;
    return n;
}

// Amplitude a_k and phase of every bin, the phases drawn in bin order from
// the seed (bins outside the band draw nothing): X_k = a_k e^{i phi_k}.
struct Bins {
    std::size_t first = 0;                 // index of the first bin in the band
    std::vector<double> amplitude, phase;  // one per bin from `first` on
};

Bins band_bins(const Iso8608Spec& spec, char road_class, std::size_t grid) {
    const double dn = 1.0 / spec.length;
    const double gd0 = iso8608_gd0(road_class);
    Bins bins;
    const auto lowest = static_cast<std::size_t>(std::max(1.0, std::floor(spec.n_min / dn + 0.5)));
    // Nyquist is grid/2 * dn = 8 n_max at least: every bin of the band fits.
    const auto highest = std::min(grid / 2 - 1, static_cast<std::size_t>(std::floor(spec.n_max / dn + 0.5)));
    bins.first = lowest;
    std::mt19937_64 engine(spec.seed);
    for (std::size_t k = lowest; k <= highest; ++k) {
        const double lo = std::max(spec.n_min, (static_cast<double>(k) - 0.5) * dn);
        const double hi = std::min(spec.n_max, (static_cast<double>(k) + 0.5) * dn);
        const double power = hi > lo ? road_detail::psd_integral(gd0, spec.waviness, lo, hi) : 0.0;
        bins.amplitude.push_back(std::sqrt(2.0 * power));
        bins.phase.push_back(road_detail::phase_from(engine()));
    }
    return bins;
}

// Heights, slopes and curvatures on the grid from the bins' complex amplitudes.
SampledProfile sample(const Bins& bins, const std::vector<double>& phase, const Iso8608Spec& spec, std::size_t grid,
                      std::string description) {
    SampledProfile out;
    out.spacing = spec.length / static_cast<double>(grid);
    // d/ds multiplies bin k by i 2 pi k / length.
    for (int order = 0; order < 3; ++order) {
        Spectrum values(grid);
        for (std::size_t i = 0; i < bins.amplitude.size(); ++i) {
            const std::size_t k = bins.first + i;
            const std::complex<double> turn(0.0, two_pi * static_cast<double>(k) / spec.length);
            std::complex<double> x = std::polar(bins.amplitude[i], phase[i]);
            for (int d = 0; d < order; ++d) x *= turn;
            values[k] = x;
        }
        road_detail::inverse_fft(values);
        std::vector<double>& into = order == 0 ? out.heights : order == 1 ? out.slopes : out.curvatures;
        into.resize(grid);
        // Re sum a_k e^{i(2 pi k j/N + phi_k)} = sum a_k cos(2 pi n_k s_j + phi_k).
        for (std::size_t j = 0; j < grid; ++j) into[j] = values[j].real();
    }
    out.description = std::move(description);
    out.shortest_wavelength = 1.0 / spec.n_max;
    return out;
}

std::string describe(const Iso8608Spec& spec, char road_class, const std::string& path) {
    std::ostringstream out;
    out.precision(15);
    out << "ISO 8608 class " << road_class << " road" << path << " (inverse FFT over " << spec.length << " m, "
        << spec.n_min << ".." << spec.n_max << " cycles/m, w " << spec.waviness << ", seed " << spec.seed << ")";
    return out.str();
}

void check_length(const Iso8608Spec& spec) {
    // At least a few bins below n_min, or the band's low edge is not resolved.
    if (!std::isfinite(spec.length) || spec.length * spec.n_min < 1.0) {
        std::ostringstream out;
        out.precision(15);
        out << "ISO 8608 road length must be at least 1/nmin = " << 1.0 / spec.n_min << " m, got " << spec.length;
        throw std::invalid_argument(out.str());
    }
}

// What the sampled road will report, known before it is made.
road_detail::DeferredFacts facts(const Iso8608Spec& spec, std::size_t grid, std::string description) {
    road_detail::DeferredFacts out;
    out.description = std::move(description);
    out.shortest_wavelength = 1.0 / spec.n_max;
    // The sampled road's period as it computes it: count times spacing.
    out.spacing = spec.length / static_cast<double>(grid);
    out.repeats_after = static_cast<double>(grid) * out.spacing;
    out.polynomial_degree = 5;
    return out;
}

}  // namespace

double isotropic_coherence(double n, double track) {
    const double x = two_pi * std::abs(n) * track;
    if (x == 0.0) return 1.0;  // x K1(x) -> 1
    if (x > 700.0) return 0.0;  // K1 underflows long before
    return x * std::cyl_bessel_k(1.0, x);
}

RoadProfilePtr make_iso8608_fft_road(const Iso8608Spec& spec) {
    const char road_class = road_detail::checked_class(spec);
    check_length(spec);
    const std::size_t grid = grid_size(spec);
    std::string description = describe(spec, road_class, "");
    auto synthesis = std::make_shared<road_detail::DeferredPaths>([spec, road_class, grid, description] {
        const Bins bins = band_bins(spec, road_class, grid);
        RoadPaths out;
        out.left = make_sampled_road(sample(bins, bins.phase, spec, grid, description));
        return out;
    });
    return road_detail::make_deferred_road(std::move(synthesis), false, facts(spec, grid, std::move(description)));
}

RoadPaths make_iso8608_paths(const Iso8608Spec& spec, double track) {
    const char road_class = road_detail::checked_class(spec);
    check_length(spec);
    if (spec.waviness != 2.0)
        throw std::invalid_argument("the isotropic coherence x K1(x) holds for waviness 2 only");
    if (!std::isfinite(track) || track <= 0.0) {
        std::ostringstream out;
        out << "ISO 8608 road track must be positive, got " << track;
        throw std::invalid_argument(out.str());
    }
    const std::size_t grid = grid_size(spec);
    std::ostringstream paths;
    paths.precision(15);
    paths << ", track " << track << " m, isotropic coherence, ";
    std::string left = describe(spec, road_class, paths.str() + "left");
    std::string right = describe(spec, road_class, paths.str() + "right");
    auto synthesis = std::make_shared<road_detail::DeferredPaths>([spec, road_class, grid, track, left, right] {
        const Bins bins = band_bins(spec, road_class, grid);
        // The signs of the phase differences: a stream of their own, so that
        // the left path stays the one-path road of the same seed.
        std::mt19937_64 signs(spec.seed ^ 0x9E3779B97F4A7C15ull);
        std::vector<double> right_phase(bins.phase.size());
        for (std::size_t i = 0; i < right_phase.size(); ++i) {
            const double n = static_cast<double>(bins.first + i) / spec.length;
            const double shift = std::acos(std::clamp(isotropic_coherence(n, track), -1.0, 1.0));
            right_phase[i] = bins.phase[i] + ((signs() >> 63) != 0 ? shift : -shift);
        }
        RoadPaths out;
        out.left = make_sampled_road(sample(bins, bins.phase, spec, grid, left));
        out.right = make_sampled_road(sample(bins, right_phase, spec, grid, right));
        return out;
    });
    RoadPaths out;
    out.left = road_detail::make_deferred_road(synthesis, false, facts(spec, grid, std::move(left)));
    out.right = road_detail::make_deferred_road(std::move(synthesis), true, facts(spec, grid, std::move(right)));
    return out;
}

}  // namespace gravelsim
