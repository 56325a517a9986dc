// The pivot-growth guard around SUNDIALS' KLU. A matrix that stays well
// conditioned but whose first pivot shrinks by 1e14 after the first
// factorisation: SUNDIALS' refactor keeps the old pivot, grows the factors by
// that ratio and (its condition estimate being fine) loses about fourteen
// digits; the guard pivots afresh and solves it to rounding.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "gravelsim/sundials/guarded_klu.hpp"
#include "gravelsim/sundials/handles.hpp"

namespace gravelsim::sundials {
namespace {

class GuardedKlu : public ::testing::Test {
protected:
    GuardedKlu() : a_(SUNSparseMatrix(2, 2, 4, CSC_MAT, ctx_.get())), x_(2, ctx_), b_(2, ctx_) {
        sunindextype* starts = SUNSparseMatrix_IndexPointers(a_.get());
        sunindextype* rows = SUNSparseMatrix_IndexValues(a_.get());
        starts[0] = 0;
        starts[1] = 2;
        starts[2] = 4;
        rows[0] = 0;
        rows[1] = 1;
        rows[2] = 0;
        rows[3] = 1;
    }

    // A = [[a00, a01], [a10, a11]], stored by columns.
    void set(double a00, double a01, double a10, double a11) {
        double* v = SUNSparseMatrix_Data(a_.get());
        v[0] = a00;
        v[1] = a10;
        v[2] = a01;
        v[3] = a11;
    }

    // Factorises the matrix as it is now (the first setup pivots, later ones refactor).
    void setup(SUNLinearSolver s) { ASSERT_EQ(SUNLinSolSetup(s, a_.get()), 0); }

    // The largest error of the solve of A x = A (1, 1).
    double solve_error(SUNLinearSolver s) {
        const double* v = SUNSparseMatrix_Data(a_.get());
        NV_Ith_S(b_.get(), 0) = v[0] + v[2];
        NV_Ith_S(b_.get(), 1) = v[1] + v[3];
        EXPECT_EQ(SUNLinSolSolve(s, a_.get(), x_.get(), b_.get(), 0.0), 0);
        return std::max(std::abs(NV_Ith_S(x_.get(), 0) - 1.0), std::abs(NV_Ith_S(x_.get(), 1) - 1.0));
    }

    Context ctx_;
    Matrix a_;
    Vector x_;
    Vector b_;
};

TEST_F(GuardedKlu, PlainRefactor_LosesTheDigitsThePivotLost) {
    // The premise of the guard: without it this solve is wrong.
    LinearSolver plain(SUNLinSol_KLU(x_.get(), a_.get(), ctx_.get()));
    ASSERT_EQ(SUNLinSolInitialize(plain.get()), 0);
    set(1, 1, 1, 2);
    setup(plain.get());
    EXPECT_LT(solve_error(plain.get()), 1e-14);
    set(1e-14, 1, 1, 2);
    setup(plain.get());
    const double error = solve_error(plain.get());
    std::printf("[ accuracy ] refactor on the old pivot: %.3g off\n", error);
    EXPECT_GT(error, 1e-6);
}

TEST_F(GuardedKlu, PoorPivotGrowth_PivotsAfreshAndSolvesToRounding) {
    auto guarded = make_guarded_klu(x_.get(), a_.get(), ctx_.get());
    ASSERT_EQ(SUNLinSolInitialize(guarded->get()), 0);
    set(1, 1, 1, 2);
    setup(guarded->get());
    EXPECT_LT(solve_error(guarded->get()), 1e-14);
    set(1e-14, 1, 1, 2);
    setup(guarded->get());
    EXPECT_LT(solve_error(guarded->get()), 1e-14);
    const KluGuardStats stats = klu_guard_stats(guarded->get());
    EXPECT_EQ(stats.repivots, 1);
    EXPECT_EQ(stats.factorisations, 2);
    EXPECT_EQ(stats.refactors, 1);
}

TEST_F(GuardedKlu, HarmlessChange_KeepsTheRefactor) {
    auto guarded = make_guarded_klu(x_.get(), a_.get(), ctx_.get());
    ASSERT_EQ(SUNLinSolInitialize(guarded->get()), 0);
    set(1, 1, 1, 2);
    setup(guarded->get());
    set(3, 1, 1, 5);
    setup(guarded->get());
    EXPECT_LT(solve_error(guarded->get()), 1e-14);
    const KluGuardStats stats = klu_guard_stats(guarded->get());
    EXPECT_EQ(stats.repivots, 0);
    EXPECT_EQ(stats.factorisations, 1);
    EXPECT_EQ(stats.refactors, 1);
}

TEST_F(GuardedKlu, RepivotRequest_FactorisesAfreshAtTheNextSetup) {
    auto guarded = make_guarded_klu(x_.get(), a_.get(), ctx_.get());
    ASSERT_EQ(SUNLinSolInitialize(guarded->get()), 0);
    set(1, 1, 1, 2);
    setup(guarded->get());
    klu_repivot_next(guarded->get(), a_.get());
    set(1e-14, 1, 1, 2);
    setup(guarded->get());
    EXPECT_LT(solve_error(guarded->get()), 1e-14);
    const KluGuardStats stats = klu_guard_stats(guarded->get());
    EXPECT_EQ(stats.factorisations, 2);
    EXPECT_EQ(stats.refactors, 0);
    EXPECT_EQ(stats.repivots, 0);
}

}  // namespace
}  // namespace gravelsim::sundials
