#pragma once
// Internal to the transient analysis: the modes of a linear DAE, for the
// modal integrator (modal_transient.cpp).
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "gravelsim/mna/linear_dae.hpp"

namespace gravelsim {

// G x + C x' = f(t), shifted by sigma (0, or 1/tstop so that neither a
// singular G, a floating node or a pure integrator, nor a mode far slower
// than the run makes the quasi-static terms huge): with G~ = G + sigma C, s = G~^-1 f,
// d the unknowns that have a derivative (q = x_d) and Y = G~^-1 C[:, d],
//
//     x = s - Y (q' - sigma q)   and, on the rows d,  Mr (q' - sigma q) + q = s_d,  Mr = Y[d, :].
//
// With Mr = U diag(mu) U^-1 and w = U^-1 q, r = U^-1 s_d, each mode obeys
// mu_k (w_k' - sigma w_k) + w_k = r_k. A mode with mu_k = 0 is algebraic,
// w_k = r_k; the others (lambda_k = sigma - 1/mu_k) are followed by their
// lag e_k = w_k - r_k, which obeys e_k' = lambda_k e_k + sigma r_k - rho_k.
// Between source corners f is a straight line, r = r_a + rho (t - a), and
// over a step tau exactly
//
//     e_k <- exp(z) e_k + tau phi1(z) (sigma r_k - rho_k) + tau^2 phi2(z) sigma rho_k,   z = lambda_k tau,
//
// phi1(z) = (e^z - 1)/z, phi2(z) = (e^z - 1 - z)/z^2: nothing grows with mu_k
// or 1/mu_k (a slow mode's quasi-static lag under a steep ramp was 1e15
// times the signal without the lag form). With P the projector onto the
// algebraic modes and Z = Y U diag(1/mu),
//
//     x  = s - Y P (s_d' - sigma s_d) + Re(sum_k Z_k e_k)
//     x' = s' + sigma Y P s_d'        + Re(sum_k Z_k (lambda_k e_k + sigma r_k - rho_k)).
//
// Only one mode of each complex-conjugate pair is kept, with twice its weight.
class ModalDecomposition {
public:
    // nullptr, with the reason in `why_not`, where G + sigma C is singular, Mr has no
    // eigenvector basis good to `max_condition`, or a mode grows by more
    // than e^max_growth over `span` (left to IDAS, whose error control sees it).
    static std::unique_ptr<ModalDecomposition> compute(const LinearDae& dae, double sigma, double span,
                                                       std::string& why_not);

    [[nodiscard]] std::size_t size() const { return n_; }
    [[nodiscard]] double sigma() const { return sigma_; }
    [[nodiscard]] std::size_t states() const { return d_.size(); }
    [[nodiscard]] std::size_t modes() const { return lambda_.size(); }  // dynamic modes kept
    [[nodiscard]] std::size_t oscillating() const { return oscillating_; }
    [[nodiscard]] double condition() const { return condition_; }
    // |Mr U - U diag(mu)| / (|Mr| |U|), Frobenius norms.
    [[nodiscard]] double backward_error() const { return backward_error_; }
    [[nodiscard]] const std::vector<std::complex<double>>& lambda() const { return lambda_; }
    [[nodiscard]] const std::vector<std::complex<double>>& mu() const { return mu_; }
    [[nodiscard]] const std::vector<int>& state_unknowns() const { return d_; }

    // s = G~^-1 b for a right-hand side b (dense, size()).
    [[nodiscard]] Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return lu_.solve(b); }
    // Z = A Y U diag(1/mu) of a combination A of the unknowns (rows x size()),
    // weights folded in (rows x modes()).
    [[nodiscard]] Eigen::MatrixXcd z_of(const Eigen::MatrixXd& combination) const;
    // U^-1 restricted to the kept dynamic modes (modes() x states()).
    [[nodiscard]] const Eigen::MatrixXcd& inverse_modes() const { return u_inverse_; }
    // U restricted to the kept dynamic modes, weights folded in (states() x modes()).
    [[nodiscard]] const Eigen::MatrixXcd& weighted_modes() const { return u_weighted_; }
    [[nodiscard]] const Eigen::MatrixXd& y() const { return y_; }
    // P = Re(U_alg U^-1_alg), states() x states().
    [[nodiscard]] const Eigen::MatrixXd& algebraic_projector() const { return algebraic_projector_; }

private:
    std::size_t n_ = 0;
    double sigma_ = 0;
    std::vector<int> d_;
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu_;
    Eigen::MatrixXd y_;                // n x m
    Eigen::MatrixXcd u_weighted_;      // m x modes
    Eigen::MatrixXcd u_inverse_;       // modes x m
    Eigen::MatrixXd algebraic_projector_;  // m x m
    std::vector<std::complex<double>> lambda_, mu_;
    std::size_t oscillating_ = 0;
    double condition_ = 0;
    double backward_error_ = 0;
};

}  // namespace gravelsim
