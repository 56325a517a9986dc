#pragma once
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gravelsim/circuit/stamp.hpp"

namespace gravelsim {

// The instant a nonlinear element is evaluated at: the unknowns x (one
// Newton iterate) and the time.
struct LoadPoint {
    double t = 0;
    std::span<const double> x;
    bool operating_point = false;  // a DC operating point: x' = 0
    // The rates x' where a transient knows them: the Jacobian of
    // dQ/dt = C(x) x' holds dC/dx x' beside c_j C(x), which an element with
    // a strongly varying capacitance adds to its dF/dx entries.
    std::span<const double> xdot = {};
    // The element's own discrete modes (a switch: on or off), which the
    // analysis keeps and changes at the element's roots.
    std::span<const int> modes = {};
};

// What a nonlinear element writes at each evaluation: its contributions to
// the network's F(x, t) (added row by row) and the values of its Jacobian
// entries dF/dx, one per entry it declared, in the order it declared them.
// Rows and columns on ground are dropped here, so elements never test for it.
class LoadOutput {
public:
    // F, its Jacobian entries and (if not empty) dF/dt.
    LoadOutput(std::span<double> f, std::span<double> jacobian, std::span<double> f_rate = {})
        : f_(f), jacobian_(jacobian), f_rate_(f_rate), wants_jacobian_(true) {}
    // F alone.
    explicit LoadOutput(std::span<double> f) : f_(f), wants_jacobian_(false) {}
    // Where the charges' derivatives are asked for too (a transient: the
    // residual holds dQ/dt = dQ/dx x'), they go into `charge_jacobian`.
    void ask_charges(std::span<double> charge_jacobian) {
        charge_jacobian_ = charge_jacobian;
        wants_charges_ = true;
    }
    void add_f(Unknown row, double value) {
        if (row != ground) f_[static_cast<std::size_t>(row)] += value;
    }
    // dF_nl/dt at fixed x, for an element whose F reads the time itself
    // (consistent starts need it); ignored when not asked for.
    void add_f_rate(Unknown row, double value) {
        if (row != ground && !f_rate_.empty()) f_rate_[static_cast<std::size_t>(row)] += value;
    }
    // Whether the Jacobian is asked for: an integrator evaluates F far more
    // often than it refactors, so F alone should cost F alone.
    [[nodiscard]] bool wants_jacobian() const { return wants_jacobian_; }
    // The k-th declared entry (k counts the element's own declarations).
    void set_jacobian(std::size_t k, double value) { jacobian_[k] = value; }
    [[nodiscard]] bool wants_charges() const { return wants_charges_; }
    // The k-th declared entry of dQ/dx (charge_pattern's order).
    void set_charge_jacobian(std::size_t k, double value) { charge_jacobian_[k] = value; }

private:
    std::span<double> f_;
    std::span<double> jacobian_;
    std::span<double> f_rate_;
    bool wants_jacobian_;
    std::span<double> charge_jacobian_;
    bool wants_charges_ = false;
};

// Several loads of one computation, evaluated together (NonlinearLoad::make_batch).
// It keeps only its layout and scratch space, never iteration state.
class LoadBatch {
public:
    virtual ~LoadBatch() = default;
    virtual void add_f(double t, std::span<const double> x, std::span<double> f) = 0;
};

// The part of an element that the analyses evaluate at every Newton
// iteration (DESIGN.md: "only nonlinear ones are evaluated per Newton
// iteration"). Its constant part, if any, still goes through stamp(); the
// equations are
//     G x + C x' + F_nl(x, t) + d/dt Q_nl(x) = B(t),
// and the analyses own Newton: DC iterates F = B with gmin and source
// stepping, the transient hands G + F_nl' + c_j C to IDAS as its Jacobian.
// An element keeps no iteration state.
class NonlinearLoad {
public:
    virtual ~NonlinearLoad() = default;
    // Every (row, col) of dF_nl/dx the element will ever write, in the order
    // load() writes them. The pattern is fixed for the run, so the sparse
    // factorisation's symbolic analysis is done once; duplicates are allowed
    // (their values add), ground rows and columns are dropped.
    virtual void jacobian_pattern(std::vector<std::pair<Unknown, Unknown>>& out) const = 0;
    // Adds F_nl(x, t) and, where out.wants_jacobian(), writes the values of
    // the declared entries (each one exactly once; exact derivatives, never
    // finite differences).
    virtual void load(const LoadPoint& at, LoadOutput& out) const = 0;
    // The (row, col) entries of dQ_nl/dx, for an element with nonlinear
    // charges (a diode's junction and diffusion charges); their values come
    // from load() where out.wants_charges(). The charges themselves are not
    // needed: the residual holds dQ/dt = (dQ/dx) x'.
    virtual void charge_pattern(std::vector<std::pair<Unknown, Unknown>>& /*out*/) const {}
    // Device step limiting in the DC Newton iteration (ngspice's pnjlim for a
    // junction): given the iterate before and after a Newton update, pull
    // x_new back where the element's law would overflow or overshoot. The
    // default leaves the update alone.
    virtual void limit_update(std::span<const double> /*x_old*/, std::span<double> /*x_new*/) const {}
    // Where the DC Newton iteration starts the element's own unknowns, when
    // it starts from nothing (all zero): a contact's compression in contact,
    // where its law has a slope.
    virtual void initial_guess(std::span<double> /*x*/) const {}

    // State events (DESIGN.md): an element with a discontinuity keeps
    // discrete modes, which the analysis stores and passes in LoadPoint, and
    // declares root functions g(x, t) whose sign changes are its events. The
    // transient locates them (IDARootInit), calls cross_root, and restarts
    // from a consistent state; the operating point settles the modes.
    [[nodiscard]] virtual std::size_t mode_count() const { return 0; }
    // The modes before anything is known (a switch's ON/OFF on its card).
    virtual void initial_modes(std::span<int> /*modes*/) const {}
    [[nodiscard]] virtual std::size_t root_count() const { return 0; }
    virtual void roots(const LoadPoint& /*at*/, std::span<double> /*g*/) const {}
    // The unknowns the root functions read, where the element can say so
    // (nullopt: any, so they are read at a projected state): roots of
    // states alone need no projection of the algebraic unknowns first.
    [[nodiscard]] virtual std::optional<std::vector<Unknown>> root_reads() const { return std::nullopt; }
    // Root `root` crossed in `direction` (+1 rising, -1 falling): the new modes.
    virtual void cross_root(std::size_t /*root*/, int /*direction*/, std::span<int> /*modes*/) const {}
    // The same, for an element whose new modes depend on the state at the
    // crossing `at` (a B source leaving a sliding band on either side); the
    // analysis calls this one.
    virtual void cross_root_at(const LoadPoint& /*at*/, std::size_t root, int direction, std::span<int> modes) const {
        cross_root(root, direction, modes);
    }
    // Whether the transient restarts where root `root` crosses even if no
    // mode changed (a B source's root that is not one of its relations, in
    // a law that may jump: a floor(), an ==, beside its u()).
    [[nodiscard]] virtual bool restarts_at(std::size_t /*root*/) const { return false; }
    // Root `root` chatters at `at` (the transient saw its mode flip back and
    // forth within a tiny interval: both sides push the state onto its
    // surface): enter a sliding mode there, Filippov's equivalent dynamics,
    // and true; false where the element has none for this root. The root
    // functions then mark where the sliding ends (a later crossing of the
    // same root), and cross_root_at leaves it.
    virtual bool slide(std::size_t /*root*/, const LoadPoint& /*at*/, std::span<int> /*modes*/) const { return false; }
    // Loads that are one computation on different unknowns (a chain's
    // springs written as one B-source law) may be evaluated together where
    // only F is asked, as SPICE loads a model's instances in one loop:
    // batch_signature() names the computation (empty: never batched), and
    // make_batch, called on one member with all of them (this one included,
    // all of one signature), gives the object that adds each one's F at
    // (t, x) exactly as load() would.
    [[nodiscard]] virtual std::string batch_signature() const { return {}; }
    [[nodiscard]] virtual std::unique_ptr<LoadBatch> make_batch(std::span<const NonlinearLoad* const> /*members*/) const {
        return nullptr;
    }

    // Whether F reads the time itself (a B source's `time`): only then does
    // load() write dF/dt (LoadOutput::add_f_rate).
    [[nodiscard]] virtual bool reads_time() const { return false; }

    // The modes the element's law gives at `at` (its hysteresis kept); true if they changed.
    virtual bool settle_modes(const LoadPoint& /*at*/, std::span<int> /*modes*/) const { return false; }
    // At every start and restart of a transient, before its consistent
    // state is solved and after (until nothing changes): relations still
    // evaluated live (a B source's u() whose argument was exactly 0 when the
    // modes were settled, or started under UIC) frozen on the side the
    // state `at` is on, and frozen ones the state is past moved to its
    // side. Other modes stay. True if a mode changed.
    virtual bool hold_relations(const LoadPoint& /*at*/, std::span<int> /*modes*/) const { return false; }

    // Whether F may jump where a root crosses (a damped contact touching
    // down, a comparison in a law), not only bend (a tyre spring lifting
    // off, a force limit): across a jump the sensitivities of the states
    // jump too, by a condition the sensitivity analysis does not apply, so
    // it refuses such elements.
    [[nodiscard]] virtual bool may_jump_at_roots() const { return mode_count() > 0; }
};

}  // namespace gravelsim
