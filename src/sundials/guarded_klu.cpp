#include "gravelsim/sundials/guarded_klu.hpp"

#include <new>

#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

namespace gravelsim::sundials {

namespace {

#if defined(SUNDIALS_INT64_T)
constexpr auto klu_pivot_growth = &klu_l_rgrowth;
#else
constexpr auto klu_pivot_growth = &klu_rgrowth;
#endif

struct Guarded {
    SUNLinearSolver klu = nullptr;
    bool fresh_next = true;     // the inner solver factorises with pivoting at its next setup
    double fresh_growth = 0.0;  // reciprocal pivot growth of the last fresh factorisation
    KluGuardStats stats;
};

Guarded& guarded(SUNLinearSolver s) { return *static_cast<Guarded*>(s->content); }

// KLU's reciprocal pivot growth of the factors now held, or a negative value where it cannot say.
double reciprocal_growth(SUNLinearSolver klu, SUNMatrix a) {
    sun_klu_common* common = SUNLinSol_KLUGetCommon(klu);
    if (klu_pivot_growth(SUNSparseMatrix_IndexPointers(a), SUNSparseMatrix_IndexValues(a), SUNSparseMatrix_Data(a),
                         SUNLinSol_KLUGetSymbolic(klu), SUNLinSol_KLUGetNumeric(klu), common) == 0)
        return -1.0;
    return common->rgrowth;
}

SUNLinearSolver_Type guarded_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID guarded_id(SUNLinearSolver) { return SUNLINEARSOLVER_KLU; }

int guarded_initialize(SUNLinearSolver s) {
    guarded(s).fresh_next = true;
    return SUNLinSolInitialize(guarded(s).klu);
}

int guarded_setup(SUNLinearSolver s, SUNMatrix a) {
    Guarded& g = guarded(s);
    const bool fresh = g.fresh_next;
    int flag = SUNLinSolSetup(g.klu, a);
    if (flag != 0) return flag;
    g.fresh_next = false;
    const double growth = reciprocal_growth(g.klu, a);
    if (fresh) {
        ++g.stats.factorisations;
        g.fresh_growth = growth;
        return 0;
    }
    ++g.stats.refactors;
    if (!(growth >= 0.0) || !(g.fresh_growth > 0.0) || growth >= klu_repivot_growth_ratio * g.fresh_growth) return 0;
    // Drops the old factors (not the matrix) so that the setup pivots anew.
    flag = SUNLinSol_KLUReInit(g.klu, a, SUNSparseMatrix_NNZ(a), SUNKLU_REINIT_PARTIAL);
    if (flag != 0) return flag;
    flag = SUNLinSolSetup(g.klu, a);
    if (flag != 0) return flag;
    ++g.stats.repivots;
    ++g.stats.factorisations;
    g.fresh_growth = reciprocal_growth(g.klu, a);
    return 0;
}

int guarded_solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, sunrealtype tol) {
    return SUNLinSolSolve(guarded(s).klu, a, x, b, tol);
}

sunindextype guarded_last_flag(SUNLinearSolver s) { return SUNLinSolLastFlag(guarded(s).klu); }

int guarded_space(SUNLinearSolver s, long* real_words, long* integer_words) {
    return SUNLinSolSpace(guarded(s).klu, real_words, integer_words);
}

int guarded_free(SUNLinearSolver s) {
    if (s == nullptr) return 0;
    if (s->content != nullptr) {
        Guarded* g = static_cast<Guarded*>(s->content);
        SUNLinSolFree(g->klu);
        delete g;
        s->content = nullptr;
    }
    SUNLinSolFreeEmpty(s);
    return 0;
}

}  // namespace

std::unique_ptr<LinearSolver> make_guarded_klu(N_Vector y, SUNMatrix a, SUNContext ctx) {
    SUNLinearSolver klu = check_created(SUNLinSol_KLU(y, a, ctx), "SUNLinSol_KLU");
    SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
    auto* g = s == nullptr ? nullptr : new (std::nothrow) Guarded;
    if (g == nullptr) {
        if (s != nullptr) SUNLinSolFreeEmpty(s);
        SUNLinSolFree(klu);
        throw SundialsError("make_guarded_klu", -1, "no memory");
    }
    g->klu = klu;
    s->content = g;
    s->ops->gettype = guarded_type;
    s->ops->getid = guarded_id;
    s->ops->initialize = guarded_initialize;
    s->ops->setup = guarded_setup;
    s->ops->solve = guarded_solve;
    s->ops->lastflag = guarded_last_flag;
    s->ops->space = guarded_space;
    s->ops->free = guarded_free;
    return std::make_unique<LinearSolver>(s);
}

void klu_repivot_next(SUNLinearSolver solver, SUNMatrix a) {
    Guarded& g = guarded(solver);
    check(SUNLinSol_KLUReInit(g.klu, a, SUNSparseMatrix_NNZ(a), SUNKLU_REINIT_PARTIAL), "SUNLinSol_KLUReInit");
    g.fresh_next = true;
}

KluGuardStats klu_guard_stats(SUNLinearSolver solver) { return guarded(solver).stats; }

}  // namespace gravelsim::sundials
