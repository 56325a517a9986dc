// The modal integrator: see modal_transient.hpp and modal_decomposition.hpp.
#include "modal_transient.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>

#include <fmt/format.h>

#include "consistent_state.hpp"
#include "exponential_responses.hpp"
#include "gravelsim/analysis/stop_request.hpp"
#include "gravelsim/circuit/waveform.hpp"
#include "modal_decomposition.hpp"
#include "source_terms.hpp"

namespace gravelsim {
namespace {

using Complex = std::complex<double>;

// The decomposition is dense: O(states^2) memory, O(states^3) time.
constexpr std::size_t max_states = 3000;

// Cost estimates for .options integrator=auto, in seconds, measured on this
// project's 2-core reference machine: a decomposition (Eigen's real
// eigen-solver with eigenvectors, the basis's complex inverse and the
// products with it), 4e-9 s per states^3: 30 ms for the 179 states of
// train20, where 2e-9 (the RLC mesh's 0.75 s for 712 states) had it chosen
// over IDAS's 15 ms; a modal row,
// ~1.5 ns per mode and term; an IDAS step of a linear network, ~48 ns per
// unknown (the RLC mesh: 98 s for 1.89 million steps of 1074 unknowns),
// taken at least once per row and some 40 times per source corner.
constexpr double eigen_seconds_per_cube = 4e-9;
constexpr double modal_seconds_per_term = 1.5e-9;
constexpr double ida_seconds_per_unknown_step = 4.8e-8;
constexpr double ida_steps_per_corner = 40.0;
// And some 30 per period of a sine source (at the default reltol).
constexpr double ida_steps_per_cycle = 30.0;
// Below this the modal run is taken regardless: either costs next to
// nothing (a process starts in about 5 ms).
constexpr double negligible_seconds = 0.005;


std::string structural_refusal(const MnaSystem& system, const TransientForm& form) {
    const Circuit& circuit = system.circuit();
    if (!circuit.integrands.empty()) return "x() or e() integrals are printed or measured";
    for (const auto& e : circuit.elements()) {
        if (e->delay_spec()) return fmt::format("{} is a delay line", e->name());
        if (e->has_sources() && !e->sources_piecewise_linear() &&
            (e->source_waveform() == nullptr || !e->source_waveform()->piece(0.0, 0.0)))
            return fmt::format("{}'s source is neither piecewise linear nor exponential in time", e->name());
    }
    std::size_t states = 0;
    for (double d : form.dae().differential()) states += d != 0.0 ? 1 : 0;
    if (states > max_states) return fmt::format("{} states (the dense decomposition stops at {})", states, max_states);
    return {};
}

std::vector<int> marked(const std::vector<char>& flags) {
    std::vector<int> out;
    for (std::size_t i = 0; i < flags.size(); ++i)
        if (flags[i] != 0) out.push_back(static_cast<int>(i));
    return out;
}

// The sources' rows that are ever nonzero, and in each segment between
// corners their value at its start and their slope (straight between
// corners: read at its middle).
// A term Re(amplitude e^{rate (t - a)}) of the sources in a segment
// starting at a, the amplitudes on `rows` (sources with the same rate
// summed).
struct ExponentialInput {
    Complex rate;
    Eigen::VectorXcd amplitude;
};

struct SourceSegments {
    std::vector<double> bounds;  // 0, corners..., tstop
    std::vector<int> rows;       // the rows of B(t) that are ever nonzero
    std::vector<Eigen::VectorXd> start, slope;  // on `rows`, per segment
    std::vector<std::vector<ExponentialInput>> exponentials;  // per segment (empty where there are none)
};

bool has_exponential_sources(const Circuit& circuit) {
    for (const auto& e : circuit.elements())
        if (e->has_sources() && !e->sources_piecewise_linear()) return true;
    return false;
}

std::vector<double> segment_bounds(const MnaSystem& system, double tstop) {
    std::vector<double> bounds{0.0};
    for (double c : system.breakpoints(0.0, tstop))
        if (c > bounds.back() && c < tstop) bounds.push_back(c);
    bounds.push_back(tstop);
    return bounds;
}

// The form's right-hand side from the MNA rows' d^k B / dt^k (`derivative`
// of an MNA row and an order): each form row is an MNA row, a differentiated
// constraint's combination of source derivatives, or a sum row's
// (SourceTerms::evaluate, exactly).
template <typename Scalar, typename Derivative>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> form_rows(const TransientForm& form, std::size_t n0, Derivative derivative) {
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> out(static_cast<Eigen::Index>(form.size()));
    auto combine = [&](const std::vector<RhsTerm>& terms) {
        Scalar sum{};
        for (const RhsTerm& term : terms) sum += term.coefficient * derivative(term.row, term.order);
        return sum;
    };
    for (std::size_t i = 0; i < n0; ++i) out(static_cast<Eigen::Index>(i)) = derivative(static_cast<int>(i), 0);
    const auto& derived = form.derived_rows();
    for (std::size_t q = 0; q < derived.size(); ++q) out(static_cast<Eigen::Index>(n0 + q)) = combine(derived[q]);
    if (form.transformed())
        for (std::size_t i = 0; i < form.size(); ++i)
            if (const std::vector<RhsTerm>* terms = form.summed_rhs(i)) out(static_cast<Eigen::Index>(i)) = combine(*terms);
    return out;
}

// Source segments where some waveform is exponential (SIN, EXP): each
// element's piece, a straight line plus exponential terms, through its
// weights; the others read at the segment's middle as below. Empty
// `bounds` where a waveform has no such form.
SourceSegments exponential_segments(const MnaSystem& system, const TransientForm& form, double tstop) {
    SourceSegments out;
    out.bounds = segment_bounds(system, tstop);
    const std::size_t segments = out.bounds.size() - 1;
    const auto n0 = static_cast<Eigen::Index>(system.size());
    std::vector<Eigen::VectorXd> value(segments), slope(segments);
    std::vector<std::vector<std::pair<Complex, Eigen::VectorXcd>>> terms(segments);
    std::vector<double> own(system.size()), weights(system.size());
    const auto as_vector = [&](const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), n0); };
    for (std::size_t s = 0; s < segments; ++s) {
        const double a = out.bounds[s], b = out.bounds[s + 1], mid = 0.5 * (a + b);
        Eigen::VectorXd f = Eigen::VectorXd::Zero(n0), df = Eigen::VectorXd::Zero(n0);
        for (const auto& e : system.circuit().elements()) {
            if (!e->has_sources()) continue;
            if (e->sources_piecewise_linear()) {
                for (int order : {0, 1}) {
                    std::fill(own.begin(), own.end(), 0.0);
                    SourceVector v(own);
                    SourceContext ctx{mid, nullptr};
                    ctx.derivative = order;
                    e->add_sources(ctx, v);
                    (order == 0 ? f : df) += as_vector(own);
                }
                continue;
            }
            const Waveform* waveform = e->source_waveform();
            const std::optional<WaveformPiece> piece = waveform != nullptr ? waveform->piece(a, b) : std::nullopt;
            if (!piece) return SourceSegments{};
            std::fill(weights.begin(), weights.end(), 0.0);
            SourceVector w(weights);
            e->add_source_weights(w);
            // Read at the middle like the others, then taken back to a.
            f += (piece->value + (mid - a) * piece->slope) * as_vector(weights);
            df += piece->slope * as_vector(weights);
            for (const ExponentialTerm& term : piece->terms) {
                auto same = std::find_if(terms[s].begin(), terms[s].end(), [&](const auto& t) { return t.first == term.rate; });
                if (same == terms[s].end()) {
                    terms[s].emplace_back(term.rate, Eigen::VectorXcd::Zero(n0));
                    same = terms[s].end() - 1;
                }
                same->second += term.amplitude * as_vector(weights).cast<Complex>();
            }
        }
        // Of the straight line through f (at the middle) with slope df: its
        // value there, the slope
        // (its derivatives of order 2 and up vanish); of Re(b e^{s (t - a)}),
        // s^k b.
        const std::size_t rows = system.size();
        value[s] = form_rows<double>(form, rows, [&](int row, int order) {
            return order == 0 ? f(row) : order == 1 ? df(row) : 0.0;
        });
        slope[s] = form_rows<double>(form, rows, [&](int row, int order) { return order == 0 ? df(row) : 0.0; });
        for (auto& term : terms[s]) {
            // A copy, not the structured binding: clang before 16 cannot capture one.
            const Complex rate = term.first;
            const Eigen::VectorXcd b = term.second;
            term.second = form_rows<Complex>(form, rows, [&](int row, int order) { return std::pow(rate, order) * b(row); });
        }
    }
    std::vector<char> nonzero(form.size(), 0);
    for (std::size_t s = 0; s < segments; ++s)
        for (std::size_t i = 0; i < form.size(); ++i) {
            const auto j = static_cast<Eigen::Index>(i);
            bool used = value[s](j) != 0.0 || slope[s](j) != 0.0;
            for (const auto& t : terms[s]) used = used || t.second(j) != Complex(0.0);
            if (used) nonzero[i] = 1;
        }
    out.rows = marked(nonzero);
    const auto count = static_cast<Eigen::Index>(out.rows.size());
    for (std::size_t s = 0; s < segments; ++s) {
        const double back = 0.5 * (out.bounds[s + 1] - out.bounds[s]);
        Eigen::VectorXd f(count), df(count);
        std::vector<ExponentialInput> inputs;
        for (const auto& t : terms[s]) inputs.push_back(ExponentialInput{.rate = t.first, .amplitude = Eigen::VectorXcd(count)});
        for (Eigen::Index j = 0; j < count; ++j) {
            const auto row = out.rows[static_cast<std::size_t>(j)];
            df(j) = slope[s](row);
            f(j) = value[s](row) - back * slope[s](row);
            for (std::size_t k = 0; k < inputs.size(); ++k) inputs[k].amplitude(j) = terms[s][k].second(row);
        }
        out.start.push_back(std::move(f));
        out.slope.push_back(std::move(df));
        out.exponentials.push_back(std::move(inputs));
    }
    return out;
}

SourceSegments source_segments(const MnaSystem& system, SourceTerms& terms, std::size_t n, double tstop) {
    SourceSegments out;
    out.bounds = segment_bounds(system, tstop);
    const std::size_t segments = out.bounds.size() - 1;
    std::vector<std::vector<double>> value(segments, std::vector<double>(n)), slope = value;
    std::vector<char> nonzero(n, 0);
    for (std::size_t s = 0; s < segments; ++s) {
        const double mid = 0.5 * (out.bounds[s] + out.bounds[s + 1]);
        terms.evaluate(mid, nullptr, 0, value[s]);
        terms.evaluate(mid, nullptr, 1, slope[s]);
        for (std::size_t i = 0; i < n; ++i)
            if (value[s][i] != 0.0 || slope[s][i] != 0.0) nonzero[i] = 1;
    }
    out.rows = marked(nonzero);
    const auto count = static_cast<Eigen::Index>(out.rows.size());
    for (std::size_t s = 0; s < segments; ++s) {
        const double back = 0.5 * (out.bounds[s + 1] - out.bounds[s]);
        Eigen::VectorXd f(count), df(count);
        for (Eigen::Index j = 0; j < count; ++j) {
            const auto row = static_cast<std::size_t>(out.rows[static_cast<std::size_t>(j)]);
            df(j) = slope[s][row];
            f(j) = value[s][row] - back * slope[s][row];
        }
        out.start.push_back(std::move(f));
        out.slope.push_back(std::move(df));
    }
    return out;
}

bool finite_sources(const SourceSegments& segments) {
    for (std::size_t s = 0; s < segments.start.size(); ++s) {
        if (!segments.start[s].allFinite() || !segments.slope[s].allFinite()) return false;
        if (!segments.exponentials.empty())
            for (const ExponentialInput& input : segments.exponentials[s])
                if (!input.amplitude.allFinite() || !std::isfinite(std::abs(input.rate))) return false;
    }
    return true;
}

// The MNA source rows that the reduced right-hand side reads differentiated
// `order` times or more (its differentiated constraints, and the sum rows
// made of them).
std::vector<char> differentiated_rows(const TransientForm& form, int order) {
    std::vector<char> out(form.original_size(), 0);
    auto mark = [&](const std::vector<RhsTerm>& terms) {
        for (const RhsTerm& term : terms)
            if (term.order >= order) out[static_cast<std::size_t>(term.row)] = 1;
    };
    for (const auto& terms : form.derived_rows()) mark(terms);
    if (form.transformed())
        for (std::size_t i = 0; i < form.size(); ++i)
            if (const std::vector<RhsTerm>* terms = form.summed_rhs(i)) mark(*terms);
    return out;
}

// Whether a source's d^order/dt^order jumps at a corner inside the run on
// one of `rows`. Where the network needed index reduction its right-hand
// side carries derivatives of the sources that fix states, so a jump of a
// source read differentiated once more is an impulse, which moves states
// (two inductors under a current source that steps share its jump,
// docs/transient.md section 3), while the modal run carries the states
// through a corner unchanged. A jump elsewhere is bounded and moves only
// algebraic unknowns, as in a network without reduction.
bool sources_break(const MnaSystem& system, const std::vector<double>& bounds, int order, const std::vector<char>& rows) {
    if (std::none_of(rows.begin(), rows.end(), [](char r) { return r != 0; })) return false;
    std::vector<double> left(system.size()), right(system.size()), left_rate(system.size()), right_rate(system.size());
    auto read = [&](double t, int k, std::vector<double>& out) {
        SourceContext ctx{t, nullptr};
        ctx.derivative = k;
        system.sources(ctx, out);
    };
    for (std::size_t k = 1; k + 1 < bounds.size(); ++k) {
        const double corner = bounds[k];
        const double before = left_of_corner(corner, bounds[k - 1]), after = right_of_corner(corner, bounds[k + 1]);
        read(before, order, left);
        read(after, order, right);
        read(before, order + 1, left_rate);
        read(after, order + 1, right_rate);
        for (std::size_t i = 0; i < left.size(); ++i) {
            if (rows[i] == 0) continue;
            // Each side taken to the corner along its own slope; the test
            // scales with what was read, whose rounding the difference
            // keeps where both sides are 0 at the corner (a PULSE's rise
            // from 0).
            const double l = left[i] + (corner - before) * left_rate[i];
            const double r = right[i] - (after - corner) * right_rate[i];
            const double scale = std::abs(l) + std::abs(r) + std::abs(left[i]) + std::abs(right[i]);
            if (std::abs(l - r) > 1e-6 * scale + 1e-300) return true;
        }
    }
    return false;
}

// The map from the form's unknowns to the given MNA unknowns (rows of T
// where floating capacitor groups made the form explicit).
Eigen::MatrixXd reading(const TransientForm& form, const std::vector<int>& rows) {
    const std::size_t n = form.size();
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(n));
    if (!form.transformed()) {
        for (std::size_t r = 0; r < rows.size(); ++r) out(static_cast<Eigen::Index>(r), rows[r]) = 1.0;
        return out;
    }
    std::vector<double> unit(n, 0.0), column(n);
    for (std::size_t l = 0; l < n; ++l) {
        unit[l] = 1.0;
        form.to_original(unit, column);
        unit[l] = 0.0;
        for (std::size_t r = 0; r < rows.size(); ++r)
            out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(l)) = column[static_cast<std::size_t>(rows[r])];
    }
    return out;
}

// G~^-1 on the source rows (size() x sources).
Eigen::MatrixXd source_responses(const ModalDecomposition& modes, const SourceSegments& segments) {
    const auto sources = static_cast<Eigen::Index>(segments.rows.size());
    const auto n = static_cast<Eigen::Index>(modes.size());
    Eigen::MatrixXd out(n, sources);
    for (Eigen::Index j = 0; j < sources; ++j) {
        Eigen::VectorXd unit = Eigen::VectorXd::Zero(n);
        unit(segments.rows[static_cast<std::size_t>(j)]) = 1.0;
        out.col(j) = modes.solve(unit);
    }
    return out;
}

// G~^-1 on the source rows for a shift sigma, or nullopt where G~ is singular.
std::optional<Eigen::MatrixXd> shifted_responses(const LinearDae& dae, double sigma, const SourceSegments& segments) {
    Eigen::SparseMatrix<double> g = dae.g_matrix() + sigma * dae.c_matrix();
    g.makeCompressed();
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(g);
    if (lu.info() != Eigen::Success) return std::nullopt;
    const auto sources = static_cast<Eigen::Index>(segments.rows.size());
    // No sources (a network started from its IC= alone): nothing to solve,
    // and Eigen's supernodal solve reads an empty right-hand side's (0, 0).
    if (sources == 0) return Eigen::MatrixXd(g.rows(), 0);
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(g.rows(), sources);
    for (Eigen::Index j = 0; j < sources; ++j) unit(segments.rows[static_cast<std::size_t>(j)], j) = 1.0;
    Eigen::MatrixXd out = lu.solve(unit);
    if (lu.info() != Eigen::Success || !out.allFinite()) return std::nullopt;
    return out;
}

// The largest quasi-static value of each read unknown over the run (at the
// segments' ends), |A s| with s = G~^-1 B: what the modal sums cancel down to
// the signal, so their rounding scales with it.
Eigen::VectorXd quasi_static_sizes(const Eigen::MatrixXd& read, const Eigen::MatrixXd& responses,
                                   const SourceSegments& segments, bool slopes) {
    const Eigen::MatrixXd through = read * responses;
    Eigen::VectorXd out = Eigen::VectorXd::Zero(through.rows());
    for (std::size_t s = 0; s < segments.start.size(); ++s) {
        const double span = segments.bounds[s + 1] - segments.bounds[s];
        // An exponential input's share is its amplitudes through G~^-1 (the
        // sums cancel down from them just as from s): without it a sine
        // behind a 364 Gohm path counted 0 for both shifts, and the unshifted
        // one left that node 1e-8 V off its 1e-11 V (difftest seed 686).
        if (!segments.exponentials.empty())
            for (const ExponentialInput& input : segments.exponentials[s])
                out = out.cwiseMax((through.cast<Complex>() * input.amplitude).cwiseAbs() *
                                   (slopes ? std::abs(input.rate) : 1.0));
        if (slopes) {
            out = out.cwiseMax((through * segments.slope[s]).cwiseAbs());
        } else {
            out = out.cwiseMax((through * segments.start[s]).cwiseAbs());
            out = out.cwiseMax((through * (segments.start[s] + span * segments.slope[s])).cwiseAbs());
        }
    }
    return out;
}

// phi_p(z) = sum_k z^k / (k + p)! for p = 1, 2: (e^z - 1)/z and
// (e^z - 1 - z)/z^2, by their series near 0 where the closed forms cancel.
Complex phi(int p, Complex z) {
    if (std::abs(z) < 0.5) {
        Complex term = p == 1 ? 1.0 : 0.5, sum = term;
        for (int k = 1; k <= 20; ++k) {
            term *= z / static_cast<double>(k + p);
            sum += term;
        }
        return sum;
    }
    const Complex e = std::exp(z);
    return p == 1 ? (e - 1.0) / z : (e - 1.0 - z) / (z * z);
}

// One decomposition's share of the rows: the read unknowns it computes.
class ModalRun {
public:
    ModalRun(const TransientForm& form, const TranSpec& tran, const ModalDecomposition& modes,
             const SourceSegments& segments, ExponentialResponses& responses, std::vector<int> value_rows,
             std::vector<int> rate_rows)
        : tran_(tran), modes_(modes), segments_(segments), responses_(responses), value_rows_(std::move(value_rows)),
          rate_rows_(std::move(rate_rows)), k_(modes.modes()) {
        const auto& d = modes_.state_unknowns();
        const auto sources = static_cast<Eigen::Index>(segments_.rows.size());
        const Eigen::MatrixXd x_sources = source_responses(modes_, segments_);
        Eigen::MatrixXd x_states(static_cast<Eigen::Index>(d.size()), sources);
        // Without sources both are empty and hold no data: a row of one would offset a null pointer.
        if (sources > 0)
            for (std::size_t k = 0; k < d.size(); ++k) x_states.row(static_cast<Eigen::Index>(k)) = x_sources.row(d[k]);
        to_modes_ = modes_.inverse_modes() * x_states.cast<Complex>();
        value_map_ = reading(form, value_rows_);
        rate_map_ = reading(form, rate_rows_);
        const Eigen::MatrixXd& value_map = value_map_;
        const Eigen::MatrixXd& rate_map = rate_map_;
        const double sigma = modes_.sigma();
        const Eigen::MatrixXd value_algebraic = (value_map * modes_.y()) * (modes_.algebraic_projector() * x_states);
        const Eigen::MatrixXd rate_algebraic = (rate_map * modes_.y()) * (modes_.algebraic_projector() * x_states);
        value_through_ = value_map * x_sources + sigma * value_algebraic;
        value_algebraic_ = value_algebraic;
        rate_through_ = rate_map * x_sources + sigma * rate_algebraic;
        split(modes_.z_of(value_map), value_re_, value_im_);
        rate_z_ = modes_.z_of(rate_map);
        Eigen::MatrixXcd z_rates = rate_z_;
        for (std::size_t j = 0; j < k_; ++j) z_rates.col(static_cast<Eigen::Index>(j)) *= modes_.lambda()[j];
        split(z_rates, rate_re_, rate_im_);
        for (auto* v : {&lag_re_, &lag_im_, &rho_re_, &rho_im_, &r_re_, &r_im_}) v->assign(k_, 0.0);
        propagator(tran_.tstep, step_);
    }

    // From the consistent state at 0+ (the form's unknowns).
    void start(std::span<const double> z) {
        const auto& d = modes_.state_unknowns();
        Eigen::VectorXcd q(static_cast<Eigen::Index>(d.size()));
        for (std::size_t k = 0; k < d.size(); ++k) q(static_cast<Eigen::Index>(k)) = z[static_cast<std::size_t>(d[k])];
        // The lags start as w - r(0+); each corner carries them on by the
        // jump of r alone (w is continuous).
        lag_ = modes_.inverse_modes() * q;
        previous_end_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(segments_.rows.size()));
        exponential_end_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d.size()));
    }

    void enter_segment(std::size_t s) {
        const Eigen::VectorXd& f_start = segments_.start[s];
        const Eigen::VectorXd& f_slope = segments_.slope[s];
        lag_ -= to_modes_ * (f_start - previous_end_).cast<Complex>();
        enter_exponentials(s);
        const Eigen::VectorXcd rho = to_modes_ * f_slope.cast<Complex>();
        const Eigen::VectorXcd r = to_modes_ * f_start.cast<Complex>();
        for (std::size_t k = 0; k < k_; ++k) {
            const auto j = static_cast<Eigen::Index>(k);
            lag_re_[k] = lag_(j).real();
            lag_im_[k] = lag_(j).imag();
            rho_re_[k] = rho(j).real();
            rho_im_[k] = rho(j).imag();
            r_re_[k] = r(j).real();
            r_im_[k] = r(j).imag();
        }
        const double sigma = modes_.sigma();
        value_start_ = value_through_ * f_start - value_algebraic_ * f_slope;
        value_slope_ = value_through_ * f_slope;
        rate_value_ = rate_through_ * f_slope + (rate_z_ * (sigma * r - rho)).real();
        rate_slope_ = sigma * (rate_z_ * rho).real();
        segment_start_ = segments_.bounds[s];
        t_lag_ = segment_start_;
        segment_ = s;
    }

    void leave_segment() {
        const double end = segments_.bounds[segment_ + 1];
        advance_to(end);
        for (std::size_t k = 0; k < k_; ++k) lag_(static_cast<Eigen::Index>(k)) = Complex(lag_re_[k], lag_im_[k]);
        previous_end_ = segments_.start[segment_] + (end - segment_start_) * segments_.slope[segment_];
        exponential_end_.setZero();
        for (std::size_t j = 0; j < exponential_rates_.size(); ++j)
            exponential_end_ += (exponential_states_[j] * std::exp(exponential_rates_[j] * (end - segment_start_))).real();
    }

    // lag <- exp(z) lag + tau phi1(z) h + tau^2 phi2(z) sigma rho, h = sigma r - rho
    // at the step's start, z = lambda tau.
    void advance_to(double t) {
        const double tau = t - t_lag_;
        if (!(tau > 0.0)) return;
        const double since = t_lag_ - segment_start_;
        t_lag_ = t;
        ++steps_;
        const Propagator* p = &step_;
        if (std::abs(tau - tran_.tstep) > 1e-9 * tran_.tstep) {
            propagator(tau, other_);
            p = &other_;
        }
        const double sigma = modes_.sigma();
        const double* er = p->e_re.data();
        const double* ei = p->e_im.data();
        const double* pr = p->p_re.data();
        const double* pi = p->p_im.data();
        const double* qr = p->q_re.data();
        const double* qi = p->q_im.data();
        const double* rr = rho_re_.data();
        const double* ri = rho_im_.data();
        const double* ar = r_re_.data();
        const double* ai = r_im_.data();
        double* lr = lag_re_.data();
        double* li = lag_im_.data();
        for (std::size_t k = 0; k < k_; ++k) {
            const double hr = sigma * (ar[k] + since * rr[k]) - rr[k];
            const double hi = sigma * (ai[k] + since * ri[k]) - ri[k];
            const double gr = sigma * rr[k], gi = sigma * ri[k];
            const double re = er[k] * lr[k] - ei[k] * li[k] + (pr[k] * hr - pi[k] * hi) + (qr[k] * gr - qi[k] * gi);
            li[k] = er[k] * li[k] + ei[k] * lr[k] + (pr[k] * hi + pi[k] * hr) + (qr[k] * gi + qi[k] * gr);
            lr[k] = re;
        }
    }

    // This run's unknowns at t (advanced to it), into the MNA-sized rows.
    void fill(double t, std::vector<double>& x, std::vector<double>& xdot) const {
        const double since = t - segment_start_;
        for (std::size_t r = 0; r < value_rows_.size(); ++r) {
            const auto j = static_cast<Eigen::Index>(r);
            x[static_cast<std::size_t>(value_rows_[r])] =
                value_start_(j) + value_slope_(j) * since + real_dot(value_re_[r], value_im_[r], lag_re_, lag_im_);
        }
        for (std::size_t r = 0; r < rate_rows_.size(); ++r) {
            const auto j = static_cast<Eigen::Index>(r);
            xdot[static_cast<std::size_t>(rate_rows_[r])] =
                rate_value_(j) + rate_slope_(j) * since + real_dot(rate_re_[r], rate_im_[r], lag_re_, lag_im_);
        }
        for (std::size_t e = 0; e < exponential_rates_.size(); ++e) {
            const Complex wave = std::exp(exponential_rates_[e] * since);
            for (std::size_t r = 0; r < value_rows_.size(); ++r)
                x[static_cast<std::size_t>(value_rows_[r])] +=
                    (exponential_values_[e](static_cast<Eigen::Index>(r)) * wave).real();
            for (std::size_t r = 0; r < rate_rows_.size(); ++r)
                xdot[static_cast<std::size_t>(rate_rows_[r])] +=
                    (exponential_rates_read_[e](static_cast<Eigen::Index>(r)) * wave).real();
        }
    }

    [[nodiscard]] long steps() const { return steps_; }
    [[nodiscard]] const ModalDecomposition& modes() const { return modes_; }
    [[nodiscard]] std::size_t reads() const { return value_rows_.size() + rate_rows_.size(); }

private:
    // The segment's exponential inputs: their particular solutions
    // Re(P e^{s (t - a)}) are added to every row, and the straight-line
    // part's states are the total's less P's, so at the corner the lags
    // take the jump of P's states (the total's are continuous).
    void enter_exponentials(std::size_t s) {
        exponential_rates_.clear();
        exponential_states_.clear();
        exponential_values_.clear();
        exponential_rates_read_.clear();
        // Without exponential sources nothing moves (and the corners of a
        // long PULSE train cost no product with U^-1).
        if (segments_.exponentials.empty()) return;
        const auto& d = modes_.state_unknowns();
        Eigen::VectorXd start = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d.size()));
        for (const ExponentialInput& input : segments_.exponentials[s]) {
            Eigen::VectorXcd b = Eigen::VectorXcd::Zero(static_cast<Eigen::Index>(modes_.size()));
            for (std::size_t j = 0; j < segments_.rows.size(); ++j)
                b(segments_.rows[j]) = input.amplitude(static_cast<Eigen::Index>(j));
            // Checked for every segment before the first row (integrate_modally).
            const Eigen::VectorXcd p = *responses_.solve(input.rate, b);
            Eigen::VectorXcd states(static_cast<Eigen::Index>(d.size()));
            for (std::size_t k = 0; k < d.size(); ++k) states(static_cast<Eigen::Index>(k)) = p(d[k]);
            start += states.real();
            exponential_rates_.push_back(input.rate);
            exponential_states_.push_back(std::move(states));
            exponential_values_.push_back(value_map_.cast<Complex>() * p);
            exponential_rates_read_.push_back(input.rate * (rate_map_.cast<Complex>() * p));
        }
        lag_ -= modes_.inverse_modes() * (start - exponential_end_).cast<Complex>();
    }

    // exp(z), tau phi1(z) and tau^2 phi2(z), z = lambda tau, of every mode.
    struct Propagator {
        std::vector<double> e_re, e_im, p_re, p_im, q_re, q_im;
    };

    static void split(const Eigen::MatrixXcd& m, std::vector<std::vector<double>>& re,
                      std::vector<std::vector<double>>& im) {
        re.assign(static_cast<std::size_t>(m.rows()), std::vector<double>(static_cast<std::size_t>(m.cols())));
        im = re;
        for (Eigen::Index r = 0; r < m.rows(); ++r)
            for (Eigen::Index c = 0; c < m.cols(); ++c) {
                re[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = m(r, c).real();
                im[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = m(r, c).imag();
            }
    }

    void propagator(double tau, Propagator& p) const {
        for (auto* v : {&p.e_re, &p.e_im, &p.p_re, &p.p_im, &p.q_re, &p.q_im}) v->resize(k_);
        for (std::size_t k = 0; k < k_; ++k) {
            const Complex z = modes_.lambda()[k] * tau;
            const Complex e = std::exp(z);
            const Complex once = tau * phi(1, z), twice = tau * tau * phi(2, z);
            p.e_re[k] = e.real();
            p.e_im[k] = e.imag();
            p.p_re[k] = once.real();
            p.p_im[k] = once.imag();
            p.q_re[k] = twice.real();
            p.q_im[k] = twice.imag();
        }
    }

    static double real_dot(const std::vector<double>& zr, const std::vector<double>& zi, const std::vector<double>& lr,
                           const std::vector<double>& li) {
        double sum = 0.0;
        for (std::size_t k = 0; k < zr.size(); ++k) sum += zr[k] * lr[k] - zi[k] * li[k];
        return sum;
    }

    const TranSpec& tran_;
    const ModalDecomposition& modes_;
    const SourceSegments& segments_;
    ExponentialResponses& responses_;
    std::vector<int> value_rows_, rate_rows_;
    Eigen::MatrixXd value_map_, rate_map_;
    // The segment's exponential inputs: rates, P's states, the read values
    // and rates of P (times the rate); the states' part at the last segment's end.
    std::vector<Complex> exponential_rates_;
    std::vector<Eigen::VectorXcd> exponential_states_, exponential_values_, exponential_rates_read_;
    Eigen::VectorXd exponential_end_;
    std::size_t k_;
    Eigen::MatrixXcd to_modes_;  // U^-1 (G~^-1 E_S)[d]: source values to r
    Eigen::MatrixXd value_through_, value_algebraic_, rate_through_;
    Eigen::MatrixXcd rate_z_;
    std::vector<std::vector<double>> value_re_, value_im_, rate_re_, rate_im_;
    std::vector<double> lag_re_, lag_im_, rho_re_, rho_im_, r_re_, r_im_;
    Eigen::VectorXcd lag_;
    Eigen::VectorXd previous_end_;
    Propagator step_, other_;
    Eigen::VectorXd value_start_, value_slope_, rate_value_, rate_slope_;
    double segment_start_ = 0.0, t_lag_ = 0.0;
    std::size_t segment_ = 0;
    long steps_ = 0;
};

std::string describe(const ModalDecomposition& m, std::size_t reads) {
    return fmt::format("sigma {:.3g}: {} states, {} dynamic modes ({} oscillating pairs), eigenvector condition {:.1e}, "
                       "backward error {:.1e}, {} read unknowns",
                       m.sigma(), m.states(), m.modes() + m.oscillating(), m.oscillating(), m.condition(),
                       m.backward_error(), reads);
}

// Every row: the runs advance together and each fills its unknowns.
TransientStats run_modes(const MnaSystem& system, const TransientForm& form, const AnalysisSpec& spec,
                         const TransientStart& start, const SourceSegments& segments, std::vector<ModalRun>& runs,
                         TransientSink& sink, const StopRequest* stop) {
    TransientStats stats;
    stats.linear_solver = "modal";
    const TranSpec& tran = *spec.tran;
    const std::vector<double> grid = output_grid(tran);
    const std::vector<double> held_row = operating_point_row(spec, start);
    ConsistentState consistent(system, form);
    std::vector<double> z(form.size()), zdot(form.size());
    std::vector<int> jumped = consistent.restart(0.0, nullptr, start.x, z, zdot, start.charges);
    if (!jumped.empty()) stats.warnings.push_back(jump_warning(system.circuit(), 0.0, jumped));
    for (ModalRun& run : runs) run.start(z);
    OriginalView original(form);
    const std::size_t n0 = form.original_size();
    std::vector<double> x(n0, std::numeric_limits<double>::quiet_NaN()), xdot = x;
    const std::vector<double> at_rest(n0, 0.0);
    const bool with_rates = sink.needs_rates();
    if (stop != nullptr) stop->note_span(tran.tstop);
    std::size_t next_row = 0;
    const auto& bounds = segments.bounds;
    for (std::size_t s = 0; s + 1 < bounds.size(); ++s) {
        for (ModalRun& run : runs) run.enter_segment(s);
        const bool last = s + 2 == bounds.size();
        for (; next_row < grid.size() && (grid[next_row] <= bounds[s + 1] + corner_tolerance(tran.tstop) || last);
             ++next_row) {
            const double t = grid[next_row];
            if (t <= 0.0) {
                // The start itself, as IDAS's runs have it: the operating point
                // at rest, or under UIC the consistent state and its rates.
                if (!held_row.empty()) sink.row(SolutionView{t, held_row, at_rest, {}}, SourceContext{t, nullptr});
                else sink.row(SolutionView{t, original.values(z), original.rates(z, zdot), {}}, SourceContext{t, nullptr});
            } else {
                for (ModalRun& run : runs) {
                    run.advance_to(t);
                    run.fill(t, x, xdot);
                }
                sink.row(SolutionView{t, x, with_rates ? std::span<const double>(xdot) : std::span<const double>{}, {}},
                         SourceContext{t, nullptr});
            }
            ++stats.rows;
            if (next_row % 256 == 0) step_done(stop, t);
        }
        for (ModalRun& run : runs) run.leave_segment();
    }
    for (const ModalRun& run : runs) {
        stats.steps = std::max(stats.steps, run.steps());
        stats.notes.push_back("modal integrator, " + describe(run.modes(), run.reads()));
    }
    return stats;
}

// Why the exponential inputs' particular solutions cannot be had (empty
// where every one can), before any row: a rate that is a natural frequency
// of the network (a resonance) leaves the run to IDAS.
std::string exponential_refusal(const TransientForm& form, const SourceSegments& segments,
                                ExponentialResponses& responses) {
    for (std::size_t s = 0; s < segments.exponentials.size(); ++s)
        for (const ExponentialInput& input : segments.exponentials[s]) {
            Eigen::VectorXcd b = Eigen::VectorXcd::Zero(static_cast<Eigen::Index>(form.size()));
            for (std::size_t j = 0; j < segments.rows.size(); ++j)
                b(segments.rows[j]) = input.amplitude(static_cast<Eigen::Index>(j));
            if (!responses.solve(input.rate, b))
                return fmt::format("G + s C is singular at a source's rate s = {:.6g}{:+.6g}j (a resonance)",
                                   input.rate.real(), input.rate.imag());
        }
    return {};
}

// Why IDAS is to be preferred by the cost estimates (empty where the modal
// integrator is the cheaper or costs next to nothing).
std::string cheaper_with_ida(const MnaSystem& system, const TransientForm& form, const TranSpec& tran,
                             const SourceSegments& segments, std::size_t read) {
    std::size_t states = 0;
    for (double d : form.dae().differential()) states += d != 0.0 ? 1 : 0;
    const double rows = std::floor((tran.tstop - tran.tstart) / tran.tstep) + 1.0;
    const double m = static_cast<double>(states);
    const double modal = eigen_seconds_per_cube * m * m * m +
                         modal_seconds_per_term * m * (1.0 + 2.0 * static_cast<double>(read)) * rows;
    const double corners = static_cast<double>(segments.bounds.size() - 1);
    double cycles = 0.0;
    for (const auto& e : system.circuit().elements())
        if (e->has_sources() && !e->sources_piecewise_linear()) cycles = std::max(cycles, e->highest_frequency() * tran.tstop);
    const double ida = ida_seconds_per_unknown_step * static_cast<double>(system.size()) *
                       (rows + ida_steps_per_corner * corners + ida_steps_per_cycle * cycles);
    if (modal <= negligible_seconds || modal <= 0.5 * ida) return {};
    return fmt::format("IDAS is estimated to be cheaper ({:.2g} s against {:.2g} s)", ida, modal);
}

// The read unknowns (values, rates) each shift is to compute: index 0 for
// sigma = 0, 1 for sigma = 1/tstop. Each goes to the shift whose
// quasi-static values over the run are the smaller (the modal sums cancel
// down to the signal from them): sigma = 0 gives the DC solution, exact for
// a network that rests at its operating point, where 1/tstop left a 0.79 mA
// source's inductor 2.4e-8 A off (difftest seed 142); sigma = 1/tstop keeps
// a mode far slower than the run harmless, where the DC share of a 1434 H
// inductor is 0.05 A and its current 1.6e-11 A (seed 91325).
struct ShiftShares {
    std::vector<int> values[2], rates[2];
};

std::optional<ShiftShares> share_by_shift(const TransientForm& form, const SourceSegments& segments,
                                          const double (&shifts)[2], const std::vector<int>& value_rows,
                                          const std::vector<int>& rate_rows) {
    const std::optional<Eigen::MatrixXd> responses[2] = {shifted_responses(form.dae(), shifts[0], segments),
                                                         shifted_responses(form.dae(), shifts[1], segments)};
    if (!responses[1]) return std::nullopt;
    ShiftShares out;
    auto share = [&](const std::vector<int>& rows, bool slopes, std::vector<int>* to) {
        if (!responses[0]) {
            to[1] = rows;
            return;
        }
        const Eigen::MatrixXd read = reading(form, rows);
        const Eigen::VectorXd at_dc = quasi_static_sizes(read, *responses[0], segments, slopes);
        const Eigen::VectorXd at_shift = quasi_static_sizes(read, *responses[1], segments, slopes);
        for (std::size_t r = 0; r < rows.size(); ++r)
            to[at_dc(static_cast<Eigen::Index>(r)) <= at_shift(static_cast<Eigen::Index>(r)) ? 0 : 1].push_back(rows[r]);
    };
    share(value_rows, false, out.values);
    share(rate_rows, true, out.rates);
    return out;
}

}  // namespace

std::optional<TransientStats> integrate_modally(const MnaSystem& system, const TransientForm& form,
                                                const AnalysisSpec& spec, const TransientStart& start,
                                                TransientSink& sink, const StopRequest* stop, std::string& why_not) {
    const IntegratorChoice choice = spec.options.integrator;
    if (choice == IntegratorChoice::bdf) {
        why_not = ".options integrator=bdf";
        return std::nullopt;
    }
    why_not = structural_refusal(system, form);
    if (!why_not.empty()) return std::nullopt;
    std::optional<ReadSet> reads = sink.reads(system.size());
    if (!reads) {
        why_not = "the output may read any unknown";
        return std::nullopt;
    }
    const TranSpec& tran = *spec.tran;
    SourceTerms terms(system, form);
    const bool exponential = has_exponential_sources(system.circuit());
    const SourceSegments segments = exponential ? exponential_segments(system, form, tran.tstop)
                                                : source_segments(system, terms, form.size(), tran.tstop);
    if (segments.bounds.empty()) {
        why_not = "a source is neither piecewise linear nor exponential in time";
        return std::nullopt;
    }
    if (!finite_sources(segments)) {
        // A ramp to 1e308 V within 1 ms: IDAS stops there and says so.
        why_not = "a source's value or slope is not a finite number";
        return std::nullopt;
    }
    if (form.reduced() && (sources_break(system, segments.bounds, 0, differentiated_rows(form, 1)) ||
                           sources_break(system, segments.bounds, 1, differentiated_rows(form, 2)))) {
        why_not = "a source steps where the network needs index reduction (an impulse that moves states)";
        return std::nullopt;
    }
    ExponentialResponses responses(form.dae());
    why_not = exponential_refusal(form, segments, responses);
    if (!why_not.empty()) return std::nullopt;
    const std::vector<int> value_rows = marked(reads->values);
    const std::vector<int> rate_rows = sink.needs_rates() ? marked(reads->rates) : std::vector<int>{};
    if (choice == IntegratorChoice::automatic) {
        why_not = cheaper_with_ida(system, form, tran, segments, value_rows.size() + rate_rows.size());
        if (!why_not.empty()) return std::nullopt;
    }
    const double shifts[2] = {0.0, 1.0 / tran.tstop};
    std::optional<ShiftShares> shares = share_by_shift(form, segments, shifts, value_rows, rate_rows);
    if (!shares) {
        why_not = "G + C/tstop is singular (a mode growing as exp(t/tstop))";
        return std::nullopt;
    }
    // The shifted decomposition always; the unshifted one where some unknown
    // is read from it, and only if it keeps every dynamic mode: without the
    // shift a mode 1e13 times slower than the others (a 650 Gohm path) put
    // the fast ones below the algebraic threshold (difftest seed 637).
    std::unique_ptr<ModalDecomposition> shifted = ModalDecomposition::compute(form.dae(), shifts[1], tran.tstop, why_not);
    if (!shifted) return std::nullopt;
    std::unique_ptr<ModalDecomposition> dc;
    if (!shares->values[0].empty() || !shares->rates[0].empty()) {
        std::string why_dc;
        dc = ModalDecomposition::compute(form.dae(), shifts[0], tran.tstop, why_dc);
        const auto dynamic = [](const ModalDecomposition& m) { return m.modes() + m.oscillating(); };
        if (!dc || dynamic(*dc) != dynamic(*shifted)) {
            dc.reset();
            for (auto* pair : {&shares->values, &shares->rates}) {
                (*pair)[1].insert((*pair)[1].end(), (*pair)[0].begin(), (*pair)[0].end());
                std::sort((*pair)[1].begin(), (*pair)[1].end());
            }
        }
    }
    std::vector<ModalRun> runs;
    runs.reserve(2);
    if (dc)
        runs.emplace_back(form, tran, *dc, segments, responses, std::move(shares->values[0]),
                          std::move(shares->rates[0]));
    if (!dc || !shares->values[1].empty() || !shares->rates[1].empty())
        runs.emplace_back(form, tran, *shifted, segments, responses, std::move(shares->values[1]),
                          std::move(shares->rates[1]));
    return run_modes(system, form, spec, start, segments, runs, sink, stop);
}

}  // namespace gravelsim
