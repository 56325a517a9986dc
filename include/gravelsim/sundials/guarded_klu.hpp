#pragma once

// KLU for IDAS with a pivot-growth guard.
//
// SUNDIALS' KLU setup refactors every Jacobian after the first with the
// first one's pivot order, and re-pivots only when the condition estimate is
// near 1/eps^(2/3). A well-conditioned matrix whose values moved by orders of
// magnitude (a switch's 1e12 ON/OFF ratio, a diode's exponential, c_j over
// decades of step size) can make an old pivot tiny: the refactor then grows
// its entries by that ratio and the solve loses as many digits, with no
// condition number to show it. The guard measures KLU's reciprocal pivot
// growth after each refactor and factorises afresh (new pivots) when it is
// far below what a fresh factorisation achieved.

#include <memory>

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "gravelsim/sundials/handles.hpp"

namespace gravelsim::sundials {

struct KluGuardStats {
    long factorisations = 0;  // with pivoting: the first, each restart, each repivot
    long refactors = 0;       // on the old pivots, kept
    long repivots = 0;        // refactors whose growth forced fresh pivots
};

// A refactor is redone with fresh pivots when its reciprocal pivot growth is
// below this fraction of the last fresh factorisation's.
inline constexpr double klu_repivot_growth_ratio = 1e-3;

// A SUNLinearSolver wrapping SUNLinSol_KLU(y, a, ctx), with the guard.
std::unique_ptr<LinearSolver> make_guarded_klu(N_Vector y, SUNMatrix a, SUNContext ctx);

// The next setup factorises `a` with fresh pivots (after an event or a
// restart, where the Jacobian's values may have jumped). `solver` from
// make_guarded_klu.
void klu_repivot_next(SUNLinearSolver solver, SUNMatrix a);

KluGuardStats klu_guard_stats(SUNLinearSolver solver);

}  // namespace gravelsim::sundials
