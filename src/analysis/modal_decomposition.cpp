#include "modal_decomposition.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

namespace gravelsim {
namespace {

// Eigenvalues of Mr this small against its largest are rounding of a zero
// one: the mode is algebraic. A real mode that fast (1e-11 of the slowest
// time constant) is indistinguishable from its quasi-static limit at any
// output step.
constexpr double algebraic_mu = 1e-11;

// U's condition number bounds how much rounding the modal sums amplify:
// 1e9 leaves ~1e-7 of the signals' size, well inside any tolerance asked.
constexpr double max_condition = 1e9;

// Eigen's solver is backward stable: its eigenpairs reproduce Mr to a few
// hundred ulps; anything worse is a failure.
constexpr double max_backward_error = 1e-11;

// A mode growing by more than e^30 over the run is left to IDAS.
constexpr double max_growth = 30.0;

double one_norm(const Eigen::MatrixXcd& m) {
    double best = 0.0;
    for (Eigen::Index j = 0; j < m.cols(); ++j) best = std::max(best, m.col(j).cwiseAbs().sum());
    return best;
}

}  // namespace

std::unique_ptr<ModalDecomposition> ModalDecomposition::compute(const LinearDae& dae, double sigma, double span,
                                                                std::string& why_not) {
    auto out = std::unique_ptr<ModalDecomposition>(new ModalDecomposition());
    ModalDecomposition& m = *out;
    m.n_ = dae.size();
    m.sigma_ = sigma;
    const Eigen::SparseMatrix<double> c = dae.c_matrix();
    Eigen::SparseMatrix<double> g = dae.g_matrix() + m.sigma_ * c;
    g.makeCompressed();
    m.lu_.compute(g);
    if (m.lu_.info() != Eigen::Success) {
        why_not = sigma == 0.0 ? "G is singular (a node or loop with no DC solution)"
                               : "G + C/tstop is singular (a mode growing as exp(t/tstop))";
        return nullptr;
    }
    const std::vector<double>& differential = dae.differential();
    for (std::size_t i = 0; i < m.n_; ++i)
        if (differential[i] != 0.0) m.d_.push_back(static_cast<int>(i));
    const auto states = static_cast<Eigen::Index>(m.d_.size());
    if (states == 0) {
        why_not = "no states";
        return nullptr;
    }
    Eigen::MatrixXd c_states(static_cast<Eigen::Index>(m.n_), states);
    for (Eigen::Index k = 0; k < states; ++k) c_states.col(k) = c.col(m.d_[static_cast<std::size_t>(k)]);
    m.y_ = m.lu_.solve(c_states);
    if (m.lu_.info() != Eigen::Success || !m.y_.allFinite()) {
        why_not = sigma == 0.0 ? "G is singular (a node or loop with no DC solution)"
                               : "G + C/tstop is singular (a mode growing as exp(t/tstop))";
        return nullptr;
    }
    // G^-1 of a nearly singular G shows in its product with G.
    double g_largest = 0.0;
    for (Eigen::Index s = 0; s < g.nonZeros(); ++s) g_largest = std::max(g_largest, std::abs(g.valuePtr()[s]));
    const double g_size = g_largest * m.y_.cwiseAbs().maxCoeff();
    if ((g * m.y_ - c_states).cwiseAbs().maxCoeff() > 1e-9 * g_size) {
        why_not = sigma == 0.0 ? "G is too close to singular" : "G + C/tstop is too close to singular";
        return nullptr;
    }
    Eigen::MatrixXd reduced(states, states);
    for (Eigen::Index k = 0; k < states; ++k) reduced.row(k) = m.y_.row(m.d_[static_cast<std::size_t>(k)]);

    Eigen::EigenSolver<Eigen::MatrixXd> eigen(reduced, true);
    if (eigen.info() != Eigen::Success) {
        why_not = "the eigenvalue iteration did not converge";
        return nullptr;
    }
    const Eigen::VectorXcd mu = eigen.eigenvalues();
    const Eigen::MatrixXcd u = eigen.eigenvectors();
    // The backward error of the decomposition, which the condition number
    // then amplifies: what the modal sums inherit. Measured on a few fixed
    // mixtures of the eigenvectors (a defect in any one shows in them all)
    // at O(states^2), not the O(states^3) of the full product.
    Eigen::MatrixXcd mixtures(states, 4);
    for (Eigen::Index c = 0; c < 4; ++c)
        for (Eigen::Index k = 0; k < states; ++k)
            mixtures(k, c) = std::complex<double>(std::cos(0.7 * static_cast<double>(k * (c + 1)) + 0.3 * c),
                                                  std::sin(1.3 * static_cast<double>(k + c)));
    const Eigen::MatrixXcd moved = u * mixtures;
    const Eigen::MatrixXcd defect = reduced.cast<std::complex<double>>() * moved - u * (mu.asDiagonal() * mixtures);
    const double scale = reduced.norm() * moved.norm();
    m.backward_error_ = scale > 0.0 ? defect.norm() / scale : 0.0;
    if (!(m.backward_error_ <= max_backward_error)) {
        why_not = fmt::format("the eigenvectors do not reproduce the network (backward error {:.1e})",
                              m.backward_error_);
        return nullptr;
    }
    Eigen::PartialPivLU<Eigen::MatrixXcd> factor(u);
    const Eigen::MatrixXcd u_inverse = factor.inverse();
    m.condition_ = one_norm(u) * one_norm(u_inverse);
    if (!(m.condition_ <= max_condition)) {
        why_not = fmt::format("the modes have no well-conditioned basis (condition {:.1e})", m.condition_);
        return nullptr;
    }
    const double largest = mu.cwiseAbs().maxCoeff();
    std::vector<Eigen::Index> kept, algebraic;
    std::vector<double> weight;
    for (Eigen::Index k = 0; k < states; ++k) {
        const std::complex<double> value = mu(k);
        if (std::abs(value) <= algebraic_mu * largest) {
            algebraic.push_back(k);
            continue;
        }
        if (value.imag() != 0.0 && k + 1 < states && mu(k + 1) == std::conj(value)) {
            kept.push_back(k);
            weight.push_back(2.0);
            ++m.oscillating_;
            ++k;
            continue;
        }
        kept.push_back(k);
        weight.push_back(1.0);
    }
    const auto modes = static_cast<Eigen::Index>(kept.size());
    m.u_weighted_.resize(states, modes);
    m.u_inverse_.resize(modes, states);
    for (Eigen::Index j = 0; j < modes; ++j) {
        const Eigen::Index k = kept[static_cast<std::size_t>(j)];
        const std::complex<double> lambda = m.sigma_ - 1.0 / mu(k);
        if (lambda.real() * span > max_growth) {
            why_not = fmt::format("a mode grows as exp({:.3g} t)", lambda.real());
            return nullptr;
        }
        m.lambda_.push_back(lambda);
        m.mu_.push_back(mu(k));
        m.u_weighted_.col(j) = weight[static_cast<std::size_t>(j)] * u.col(k);
        m.u_inverse_.row(j) = u_inverse.row(k);
    }
    Eigen::MatrixXcd projector = Eigen::MatrixXcd::Zero(states, states);
    for (Eigen::Index k : algebraic) projector += u.col(k) * u_inverse.row(k);
    m.algebraic_projector_ = projector.real();
    return out;
}

Eigen::MatrixXcd ModalDecomposition::z_of(const Eigen::MatrixXd& combination) const {
    Eigen::MatrixXcd out = (combination * y_).cast<std::complex<double>>() * u_weighted_;
    for (Eigen::Index j = 0; j < out.cols(); ++j) out.col(j) /= mu_[static_cast<std::size_t>(j)];
    return out;
}

}  // namespace gravelsim
