// The modal integrator: see modal_transient.hpp and modal_decomposition.hpp.
#include "modal_transient.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>

#include <fmt/format.h>

#include "consistent_state.hpp"
#include "gravelsim/analysis/simulation_error.hpp"
#include "gravelsim/analysis/stop_request.hpp"
#include "modal_decomposition.hpp"
#include "source_terms.hpp"

namespace gravelsim {
namespace {

using Complex = std::complex<double>;

// The decomposition is dense: O(states^2) memory, O(states^3) time.
constexpr std::size_t max_states = 3000;

// Cost estimates for .options integrator=auto, in seconds, measured on this
// project's 2-core reference machine: Eigen's real eigen-solver with
// eigenvectors, 6.0 s for 1074 states (4.8e-9 s per states^3); a modal row,
// ~1.5 ns per mode and term; an IDAS step of a linear network, ~48 ns per
// unknown (the RLC mesh: 98 s for 1.89 million steps of 1074 unknowns),
// taken at least once per row and some 40 times per source corner.
constexpr double eigen_seconds_per_cube = 5e-9;
constexpr double modal_seconds_per_term = 1.5e-9;
constexpr double ida_seconds_per_unknown_step = 4.8e-8;
constexpr double ida_steps_per_corner = 40.0;
// Below this the modal run is taken regardless: either costs next to nothing.
constexpr double negligible_seconds = 0.02;

// The relative DAE residual of a checked row beyond which the run stops:
// the modal sums are not a solution at all. The accuracy itself is the
// decomposition's (its backward error and condition number, checked before
// the run); the residual of a correct run is rounding of terms that G~^-1
// can make far larger than the signals (1.7e-5 of the terms on difftest
// held-out seed 91187, whose printed columns are within 2e-7 of a tight
// IDAS run), so this is a guard against gross failure, not a tolerance.
constexpr double max_relative_residual = 1e-3;
constexpr std::size_t residual_checks = 16;

std::string structural_refusal(const MnaSystem& system, const TransientForm& form) {
    if (form.reduced()) return "the network needs index reduction (a state fixed by sources)";
    const Circuit& circuit = system.circuit();
    if (!circuit.integrands.empty()) return "x() or e() integrals are printed or measured";
    for (const auto& e : circuit.elements()) {
        if (e->delay_spec()) return fmt::format("{} is a delay line", e->name());
        if (e->has_sources() && !e->sources_piecewise_linear())
            return fmt::format("{}'s source is not piecewise linear in time", e->name());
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

// The sources' rows that are ever nonzero, and their values and slopes in
// each segment (straight between corners: read at its middle).
struct SourceSegments {
    std::vector<double> bounds;  // 0, corners..., tstop
    std::vector<int> rows;       // the rows of B(t) that are ever nonzero
    double peak = 0.0;           // the largest |B_i(t)|, at the segments' ends
};

SourceSegments source_segments(const MnaSystem& system, SourceTerms& terms, std::size_t n, double tstop) {
    SourceSegments out;
    out.bounds.push_back(0.0);
    for (double c : system.breakpoints(0.0, tstop))
        if (c > out.bounds.back() && c < tstop) out.bounds.push_back(c);
    out.bounds.push_back(tstop);
    std::vector<char> nonzero(n, 0);
    std::vector<double> value(n), slope(n);
    for (std::size_t s = 0; s + 1 < out.bounds.size(); ++s) {
        const double mid = 0.5 * (out.bounds[s] + out.bounds[s + 1]);
        const double half = 0.5 * (out.bounds[s + 1] - out.bounds[s]);
        terms.evaluate(mid, nullptr, 0, value);
        terms.evaluate(mid, nullptr, 1, slope);
        for (std::size_t i = 0; i < value.size(); ++i) {
            if (value[i] != 0.0 || slope[i] != 0.0) nonzero[i] = 1;
            out.peak = std::max(out.peak, std::abs(value[i]) + half * std::abs(slope[i]));
        }
    }
    out.rows = marked(nonzero);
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

class ModalRun {
public:
    ModalRun(const MnaSystem& system, const TransientForm& form, const AnalysisSpec& spec,
             const ModalDecomposition& modes, SourceSegments segments, const ReadSet& reads, bool with_rates)
        : system_(system), form_(form), spec_(spec), tran_(*spec.tran), modes_(modes), segments_(std::move(segments)),
          sources_(system, form), original_(form), value_rows_(marked(reads.values)),
          rate_rows_(with_rates ? marked(reads.rates) : std::vector<int>{}), with_rates_(with_rates),
          n_(form.size()), n0_(form.original_size()), k_(modes.modes()) {
        const auto& d = modes_.state_unknowns();
        const auto sources = static_cast<Eigen::Index>(segments_.rows.size());
        Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n_), sources);
        for (Eigen::Index j = 0; j < sources; ++j) unit(segments_.rows[static_cast<std::size_t>(j)], j) = 1.0;
        x_sources_.resize(static_cast<Eigen::Index>(n_), sources);
        for (Eigen::Index j = 0; j < sources; ++j) x_sources_.col(j) = modes_.solve(unit.col(j));
        x_states_.resize(static_cast<Eigen::Index>(d.size()), sources);
        for (std::size_t k = 0; k < d.size(); ++k) x_states_.row(static_cast<Eigen::Index>(k)) = x_sources_.row(d[k]);
        to_modes_ = modes_.inverse_modes() * x_states_.cast<Complex>();
        const Eigen::MatrixXd value_map = reading(value_rows_), rate_map = reading(rate_rows_);
        value_direct_ = value_map * x_sources_;
        value_algebraic_ = (value_map * modes_.y()) * (modes_.algebraic_projector() * x_states_);
        rate_direct_ = rate_map * x_sources_;
        rate_algebraic_ = (rate_map * modes_.y()) * (modes_.algebraic_projector() * x_states_);
        split(modes_.z_of(value_map), value_re_, value_im_);
        rate_z_ = modes_.z_of(rate_map);
        Eigen::MatrixXcd z_rates = rate_z_;
        for (std::size_t j = 0; j < k_; ++j) z_rates.col(static_cast<Eigen::Index>(j)) *= modes_.lambda()[j];
        split(z_rates, rate_re_, rate_im_);
        lag_re_.assign(k_, 0.0);
        lag_im_.assign(k_, 0.0);
        rho_re_.assign(k_, 0.0);
        rho_im_.assign(k_, 0.0);
        r_re_.assign(k_, 0.0);
        r_im_.assign(k_, 0.0);
        propagator(tran_.tstep, step_);
    }

    TransientStats execute(const TransientStart& start, TransientSink& sink, const StopRequest* stop) {
        stats_.linear_solver = "modal";
        const std::vector<double> grid = output_grid(tran_);
        const std::vector<double> held_row = operating_point_row(spec_, start);
        ConsistentState consistent(system_, form_);
        std::vector<double> z(n_), zdot(n_);
        std::vector<int> jumped = consistent.restart(0.0, nullptr, start.x, z, zdot, start.charges);
        if (!jumped.empty()) stats_.warnings.push_back(jump_warning(system_.circuit(), 0.0, jumped));
        const auto& d = modes_.state_unknowns();
        Eigen::VectorXcd q(static_cast<Eigen::Index>(d.size()));
        for (std::size_t k = 0; k < d.size(); ++k) q(static_cast<Eigen::Index>(k)) = z[static_cast<std::size_t>(d[k])];
        // The lags start as w - r(0+); later segments carry them on across
        // each corner by the jump of r alone (w is continuous).
        Eigen::VectorXcd lag = modes_.inverse_modes() * q;

        x_.assign(n0_, std::numeric_limits<double>::quiet_NaN());
        xdot_.assign(n0_, std::numeric_limits<double>::quiet_NaN());
        const std::vector<double> at_rest(n0_, 0.0);
        const std::size_t check_every = std::max<std::size_t>(1, grid.size() / residual_checks);
        if (stop != nullptr) stop->note_span(tran_.tstop);
        std::size_t next_row = 0;
        const auto sources = static_cast<Eigen::Index>(segments_.rows.size());
        Eigen::VectorXd f_start(sources), f_end = Eigen::VectorXd::Zero(sources);
        f_slope_.resize(sources);
        std::vector<double> b_mid(n_), b_slope(n_);
        const auto& bounds = segments_.bounds;
        for (std::size_t s = 0; s + 1 < bounds.size(); ++s) {
            const double a = bounds[s], end = bounds[s + 1];
            const double mid = 0.5 * (a + end);
            read_sources(mid, 0, b_mid);
            read_sources(mid, 1, b_slope);
            for (Eigen::Index j = 0; j < sources; ++j) {
                const auto row = static_cast<std::size_t>(segments_.rows[static_cast<std::size_t>(j)]);
                f_slope_(j) = b_slope[row];
                f_start(j) = b_mid[row] - (mid - a) * b_slope[row];
            }
            const Eigen::VectorXd jump = s == 0 ? Eigen::VectorXd(f_start) : Eigen::VectorXd(f_start - f_end);
            lag -= to_modes_ * jump.cast<Complex>();
            const Eigen::VectorXcd rho = to_modes_ * f_slope_.cast<Complex>();
            r_start_ = to_modes_ * f_start.cast<Complex>();
            for (std::size_t k = 0; k < k_; ++k) {
                const auto j = static_cast<Eigen::Index>(k);
                lag_re_[k] = lag(j).real();
                lag_im_[k] = lag(j).imag();
                rho_re_[k] = rho(j).real();
                rho_im_[k] = rho(j).imag();
                r_re_[k] = r_start_(j).real();
                r_im_[k] = r_start_(j).imag();
            }
            f_start_ = f_start;
            rho_ = rho;
            const double sigma = modes_.sigma();
            const Eigen::MatrixXd value_through = value_direct_ + sigma * value_algebraic_;
            value_start_ = value_through * f_start - value_algebraic_ * f_slope_;
            value_slope_ = value_through * f_slope_;
            rate_value_ = (rate_direct_ + sigma * rate_algebraic_) * f_slope_ +
                          (rate_z_ * (sigma * r_start_ - rho)).real();
            rate_slope_ = sigma * (rate_z_ * rho).real();
            segment_start_ = a;
            double t_lag = a;
            const bool last = s + 2 == bounds.size();
            for (; next_row < grid.size() && (grid[next_row] <= end + corner_tolerance(tran_.tstop) || last);
                 ++next_row) {
                const double t = grid[next_row];
                advance(t_lag - a, t - t_lag);
                t_lag = t;
                if (t <= 0.0) {
                    // The start itself, as IDAS's runs have it: the operating point
                    // at rest, or under UIC the consistent state and its rates.
                    if (!held_row.empty()) sink.row(SolutionView{t, held_row, at_rest, {}}, SourceContext{t, nullptr});
                    else
                        sink.row(SolutionView{t, original_.values(z), original_.rates(z, zdot), {}},
                                 SourceContext{t, nullptr});
                } else {
                    fill_row(t);
                    sink.row(SolutionView{t, x_, with_rates_ ? std::span<const double>(xdot_) : std::span<const double>{},
                                          {}},
                             SourceContext{t, nullptr});
                }
                ++stats_.rows;
                if (next_row % check_every == 0 || next_row + 1 == grid.size())
                    check_residual(t, b_mid, b_slope, mid);
                if (next_row % 256 == 0) step_done(stop, t);
            }
            advance(t_lag - a, end - t_lag);
            for (std::size_t k = 0; k < k_; ++k) lag(static_cast<Eigen::Index>(k)) = Complex(lag_re_[k], lag_im_[k]);
            f_end = f_start + (end - a) * f_slope_;
        }
        stats_.notes.push_back(fmt::format(
            "modal integrator: {} states, {} dynamic modes ({} oscillating pairs), eigenvector condition {:.1e}, "
            "largest relative DAE residual of {} checked rows {:.1e}",
            modes_.states(), k_ + modes_.oscillating(), modes_.oscillating(), modes_.condition(), checked_,
            largest_residual_));
        return stats_;
    }

private:
    // The map from the form's unknowns to the given MNA unknowns (rows of T
    // where floating capacitor groups made the form explicit).
    Eigen::MatrixXd reading(const std::vector<int>& rows) const {
        Eigen::MatrixXd out = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(n_));
        if (!form_.transformed()) {
            for (std::size_t r = 0; r < rows.size(); ++r) out(static_cast<Eigen::Index>(r), rows[r]) = 1.0;
            return out;
        }
        std::vector<double> unit(n_, 0.0), column(n_);
        for (std::size_t l = 0; l < n_; ++l) {
            unit[l] = 1.0;
            form_.to_original(unit, column);
            unit[l] = 0.0;
            for (std::size_t r = 0; r < rows.size(); ++r)
                out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(l)) = column[static_cast<std::size_t>(rows[r])];
        }
        return out;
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
        p.e_re.resize(k_);
        p.e_im.resize(k_);
        p.p_re.resize(k_);
        p.p_im.resize(k_);
        p.q_re.resize(k_);
        p.q_im.resize(k_);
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

    void read_sources(double t, int order, std::vector<double>& b) { sources_.evaluate(t, nullptr, order, b); }

    // lag <- exp(z) lag + tau phi1(z) h + tau^2 phi2(z) sigma rho, h = sigma r - rho
    // at the step's start, `since` the segment's.
    void advance(double since, double tau) {
        if (!(tau > 0.0)) return;
        ++stats_.steps;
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

    static double real_dot(const std::vector<double>& zr, const std::vector<double>& zi, const std::vector<double>& lr,
                           const std::vector<double>& li) {
        double sum = 0.0;
        for (std::size_t k = 0; k < zr.size(); ++k) sum += zr[k] * lr[k] - zi[k] * li[k];
        return sum;
    }

    void fill_row(double t) {
        const double since = t - segment_start_;
        for (std::size_t r = 0; r < value_rows_.size(); ++r) {
            const auto j = static_cast<Eigen::Index>(r);
            x_[static_cast<std::size_t>(value_rows_[r])] =
                value_start_(j) + value_slope_(j) * since + real_dot(value_re_[r], value_im_[r], lag_re_, lag_im_);
        }
        for (std::size_t r = 0; r < rate_rows_.size(); ++r) {
            const auto j = static_cast<Eigen::Index>(r);
            xdot_[static_cast<std::size_t>(rate_rows_[r])] =
                rate_value_(j) + rate_slope_(j) * since + real_dot(rate_re_[r], rate_im_[r], lag_re_, lag_im_);
        }
    }

    // Every unknown at t, from the modes, and the DAE's residual there
    // against the size of its terms: what the condition number promised.
    void check_residual(double t, const std::vector<double>& b_mid, const std::vector<double>& b_slope, double mid) {
        // q' - sigma q and q'' - sigma q' from the lags, as the rows have them.
        const double sigma = modes_.sigma();
        const double since = t - segment_start_;
        Eigen::VectorXcd rate(static_cast<Eigen::Index>(k_)), accel(static_cast<Eigen::Index>(k_));
        for (std::size_t k = 0; k < k_; ++k) {
            const auto j = static_cast<Eigen::Index>(k);
            const Complex lag(lag_re_[k], lag_im_[k]);
            const Complex r = r_start_(j) + since * rho_(j);
            rate(j) = -lag / modes_.mu()[k];
            accel(j) = -(modes_.lambda()[k] * lag + sigma * r - rho_(j)) / modes_.mu()[k];
        }
        const Eigen::VectorXd f_now = f_start_ + since * f_slope_;
        const Eigen::VectorXd s = x_sources_ * f_now;
        const Eigen::VectorXd s_rate = x_sources_ * f_slope_;
        const Eigen::VectorXd algebraic_rate = modes_.algebraic_projector() * (x_states_ * (f_slope_ - sigma * f_now));
        const Eigen::VectorXd algebraic_accel = -sigma * (modes_.algebraic_projector() * (x_states_ * f_slope_));
        const Eigen::VectorXd q_rate = (modes_.weighted_modes() * rate).real() + algebraic_rate;
        const Eigen::VectorXd q_accel = (modes_.weighted_modes() * accel).real() + algebraic_accel;
        const Eigen::VectorXd x = s - modes_.y() * q_rate;
        const Eigen::VectorXd xdot = s_rate - modes_.y() * q_accel;
        std::vector<double> residual(n_);
        for (std::size_t i = 0; i < n_; ++i) residual[i] = b_mid[i] + (t - mid) * b_slope[i];
        std::vector<double> xs(x.data(), x.data() + x.size()), xdots(xdot.data(), xdot.data() + xdot.size());
        const double f_size = *std::max_element(residual.begin(), residual.end(),
                                                [](double p, double q) { return std::abs(p) < std::abs(q); });
        form_.dae().residual_from(xs, xdots, residual);
        double largest = 0.0;
        for (double v : residual) largest = std::max(largest, std::abs(v));
        // Against the run's size, not the row's alone: a network at rest
        // has only rounding in its terms.
        const double scale = std::max(std::abs(f_size) + terms_size(xs, xdots), segments_.peak);
        const double relative = scale > 0.0 ? largest / scale : 0.0;
        // x = s - Y q' is the small difference of large vectors where G^-1
        // amplifies (a slow mode's quasi-static value under a steep source,
        // the rate of a 37 kH inductor's current): each equation is allowed
        // the rounding of the magnitudes its terms are computed from,
        // amplified by the basis.
        // The terms each lag-derived rate is the difference of (lambda = sigma - 1/mu
        // cancels to nothing on a pure integrator).
        Eigen::VectorXd rate_terms(static_cast<Eigen::Index>(k_)), accel_terms(static_cast<Eigen::Index>(k_));
        for (std::size_t k = 0; k < k_; ++k) {
            const auto j = static_cast<Eigen::Index>(k);
            const double inverse_mu = 1.0 / std::abs(modes_.mu()[k]);
            const double lag = std::abs(Complex(lag_re_[k], lag_im_[k]));
            rate_terms(j) = lag * inverse_mu;
            accel_terms(j) = ((sigma + inverse_mu) * lag + sigma * std::abs(r_start_(j) + since * rho_(j)) +
                              std::abs(rho_(j))) * inverse_mu;
        }
        const Eigen::VectorXd rate_size = modes_.weighted_modes().cwiseAbs() * rate_terms + algebraic_rate.cwiseAbs();
        const Eigen::VectorXd accel_size = modes_.weighted_modes().cwiseAbs() * accel_terms + algebraic_accel.cwiseAbs();
        const Eigen::VectorXd x_size = s.cwiseAbs() + modes_.y().cwiseAbs() * rate_size;
        const Eigen::VectorXd xdot_size = s_rate.cwiseAbs() + modes_.y().cwiseAbs() * accel_size;
        const double amplification = 1e3 * std::numeric_limits<double>::epsilon() * modes_.condition();
        const std::vector<double> allowed = row_sizes(x_size, xdot_size);
        // Far below any tolerance a run is given (SPICE's abstol is 1e-12 A).
        const double floor = 1e-3 * std::min(spec_.options.abstol, spec_.options.vntol);
        bool within = true;
        for (std::size_t i = 0; i < n_; ++i)
            within = within && std::abs(residual[i]) <= max_relative_residual * scale + amplification * allowed[i] + floor;
        ++checked_;
        largest_residual_ = std::max(largest_residual_, relative);
        if (!within)
            throw SimulationError(fmt::format("transient analysis (modal integrator) lost its accuracy at t = {:.9g} s: "
                                              "the equations' residual is {:.1e} of their terms (eigenvector condition "
                                              "{:.1e}); .options integrator=bdf integrates this network with IDAS",
                                              t, relative, modes_.condition()),
                                  t, "modal residual");
    }

    // sum_j |G_ij| x_j + |C_ij| xdot_j of magnitudes, row by row.
    std::vector<double> row_sizes(const Eigen::VectorXd& x, const Eigen::VectorXd& xdot) const {
        const LinearDae& dae = form_.dae();
        const auto& starts = dae.column_starts();
        const auto& rows = dae.row_indices();
        const auto& g = dae.g_values();
        const auto& c = dae.c_values();
        std::vector<double> out(n_, 0.0);
        for (std::size_t j = 0; j < n_; ++j)
            for (int s = starts[j]; s < starts[j + 1]; ++s) {
                const auto slot = static_cast<std::size_t>(s);
                out[static_cast<std::size_t>(rows[slot])] += std::abs(g[slot]) * x(static_cast<Eigen::Index>(j)) +
                                                              std::abs(c[slot]) * xdot(static_cast<Eigen::Index>(j));
            }
        return out;
    }

    // The largest |G_ij x_j| and |C_ij x'_j|: the size of the equations' terms.
    double terms_size(const std::vector<double>& x, const std::vector<double>& xdot) const {
        const LinearDae& dae = form_.dae();
        const auto& starts = dae.column_starts();
        const auto& g = dae.g_values();
        const auto& c = dae.c_values();
        double size = 0.0;
        for (std::size_t j = 0; j < n_; ++j)
            for (int s = starts[j]; s < starts[j + 1]; ++s) {
                const auto slot = static_cast<std::size_t>(s);
                size = std::max({size, std::abs(g[slot] * x[j]), std::abs(c[slot] * xdot[j])});
            }
        return size;
    }

    const MnaSystem& system_;
    const TransientForm& form_;
    const AnalysisSpec& spec_;
    const TranSpec& tran_;
    const ModalDecomposition& modes_;
    SourceSegments segments_;
    SourceTerms sources_;
    OriginalView original_;
    std::vector<int> value_rows_, rate_rows_;
    bool with_rates_;
    std::size_t n_, n0_, k_;
    Eigen::MatrixXd x_sources_;        // G^-1 on the source rows (n x sources)
    Eigen::MatrixXd x_states_;         // its rows d
    Eigen::MatrixXcd to_modes_;        // U^-1 (G^-1 E_S)[d]: source values to r
    Eigen::MatrixXd value_direct_, value_algebraic_, rate_direct_, rate_algebraic_;
    Eigen::MatrixXcd rate_z_;
    std::vector<std::vector<double>> value_re_, value_im_, rate_re_, rate_im_;
    std::vector<double> lag_re_, lag_im_, rho_re_, rho_im_, r_re_, r_im_;
    Eigen::VectorXcd r_start_, rho_;
    Propagator step_, other_;
    Eigen::VectorXd f_start_, f_slope_ = Eigen::VectorXd::Zero(0);
    Eigen::VectorXd value_start_, value_slope_, rate_value_, rate_slope_;
    double segment_start_ = 0.0;
    std::vector<double> x_, xdot_;
    std::size_t checked_ = 0;
    double largest_residual_ = 0.0;
    TransientStats stats_;
};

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
    SourceSegments segments = source_segments(system, terms, form.size(), tran.tstop);
    if (choice == IntegratorChoice::automatic) {
        std::size_t states = 0;
        for (double d : form.dae().differential()) states += d != 0.0 ? 1 : 0;
        const double rows = std::floor((tran.tstop - tran.tstart) / tran.tstep) + 1.0;
        const double read = static_cast<double>(marked(reads->values).size() +
                                                (sink.needs_rates() ? marked(reads->rates).size() : 0));
        const double m = static_cast<double>(states);
        const double modal = eigen_seconds_per_cube * m * m * m + modal_seconds_per_term * m * (1.0 + 2.0 * read) * rows;
        const double corners = static_cast<double>(segments.bounds.size() - 1);
        const double ida = ida_seconds_per_unknown_step * static_cast<double>(system.size()) *
                           (rows + ida_steps_per_corner * corners);
        if (modal > negligible_seconds && modal > 0.5 * ida) {
            why_not = fmt::format("IDAS is estimated to be cheaper ({:.2g} s against {:.2g} s)", ida, modal);
            return std::nullopt;
        }
    }
    std::unique_ptr<ModalDecomposition> modes = ModalDecomposition::compute(form.dae(), tran.tstop, why_not);
    if (!modes) return std::nullopt;
    ModalRun run(system, form, spec, *modes, std::move(segments), *reads, sink.needs_rates());
    return run.execute(start, sink, stop);
}

}  // namespace gravelsim
