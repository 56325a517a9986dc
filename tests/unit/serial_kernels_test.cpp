// The compiled N_Vector kernels give bit for bit what SUNDIALS' own serial
// kernels give (called directly, N_V..._Serial), for the coefficient special
// cases SUNDIALS distinguishes and with the output aliasing an input, as IDA
// calls them. The weighted RMS norm of one vector, summed in partial sums,
// agrees to rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "gravelsim/sundials/handles.hpp"
#include "gravelsim/sundials/serial_kernels.hpp"

namespace gravelsim::sundials {
namespace {

constexpr std::size_t n = 1003;  // not a multiple of any unrolling

class SerialKernels : public ::testing::Test {
protected:
    // A vector with our kernels (as gravelsim makes them) and one with SUNDIALS' own.
    N_Vector ours() { return keep(N_VClone(mine_.get())); }
    N_Vector plain() { return keep(N_VNew_Serial(static_cast<sunindextype>(n), ctx_.get())); }

    void fill(N_Vector v, double lo = -3.0, double hi = 5.0) {
        std::uniform_real_distribution<double> d(lo, hi);
        for (std::size_t i = 0; i < n; ++i) NV_Ith_S(v, i) = d(random_);
    }
    static void copy(N_Vector from, N_Vector to) { std::memcpy(NV_DATA_S(to), NV_DATA_S(from), n * sizeof(double)); }
    static bool same_bits(N_Vector a, N_Vector b) { return std::memcmp(NV_DATA_S(a), NV_DATA_S(b), n * sizeof(double)) == 0; }
    static bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

    Context ctx_;
    Vector mine_{n, ctx_};
    std::mt19937_64 random_{20261216};

private:
    N_Vector keep(N_Vector v) {
        held_.emplace_back(v, N_VDestroy);
        return v;
    }
    std::vector<std::unique_ptr<std::remove_pointer_t<N_Vector>, void (*)(N_Vector)>> held_;
};

const double coefficients[][2] = {{1, 1},   {1, -1}, {-1, 1},   {-1, -1}, {2.5, 2.5}, {2.5, -2.5}, {1, 0.3},
                                  {0.3, 1}, {-1, 0.3}, {0.3, -1}, {0.7, 0.3}, {0, 1},   {1, 0},      {0.3, 0}};

TEST_F(SerialKernels, LinearSum_EveryCoefficientCaseAndAliasing_BitIdentical) {
    for (const auto& [a, b] : coefficients) {
        for (int alias = 0; alias < 3; ++alias) {  // z separate, z = x, z = y
            N_Vector x1 = ours(), y1 = ours(), z1 = ours(), x2 = plain(), y2 = plain(), z2 = plain();
            fill(x1);
            fill(y1);
            copy(x1, x2);
            copy(y1, y2);
            N_Vector out1 = alias == 1 ? x1 : alias == 2 ? y1 : z1;
            N_Vector out2 = alias == 1 ? x2 : alias == 2 ? y2 : z2;
            N_VLinearSum(a, x1, b, y1, out1);
            N_VLinearSum_Serial(a, x2, b, y2, out2);
            EXPECT_TRUE(same_bits(out1, out2)) << "a = " << a << ", b = " << b << ", alias " << alias;
        }
    }
}

TEST_F(SerialKernels, ElementwiseKernels_BitIdentical) {
    N_Vector x1 = ours(), y1 = ours(), z1 = ours(), x2 = plain(), y2 = plain(), z2 = plain();
    fill(x1);
    fill(y1, 0.5, 4.0);
    NV_Ith_S(x1, 7) = 0.0;  // for the inverse test
    copy(x1, x2);
    copy(y1, y2);
    for (double c : {1.0, -1.0, 0.37}) {
        N_VScale(c, x1, z1);
        N_VScale_Serial(c, x2, z2);
        EXPECT_TRUE(same_bits(z1, z2)) << "scale by " << c;
    }
    N_VScale(0.37, z1, z1);
    N_VScale_Serial(0.37, z2, z2);
    EXPECT_TRUE(same_bits(z1, z2)) << "scale in place";
    N_VProd(x1, y1, z1);
    N_VProd_Serial(x2, y2, z2);
    EXPECT_TRUE(same_bits(z1, z2)) << "prod";
    N_VDiv(x1, y1, z1);
    N_VDiv_Serial(x2, y2, z2);
    EXPECT_TRUE(same_bits(z1, z2)) << "div";
    N_VAbs(x1, z1);
    N_VAbs_Serial(x2, z2);
    EXPECT_TRUE(same_bits(z1, z2)) << "abs";
    N_VInv(y1, z1);
    N_VInv_Serial(y2, z2);
    EXPECT_TRUE(same_bits(z1, z2)) << "inv";
    N_VAddConst(x1, 0.125, z1);
    N_VAddConst_Serial(x2, 0.125, z2);
    EXPECT_TRUE(same_bits(z1, z2)) << "addconst";
    N_VConst(3.25, z1);
    N_VConst_Serial(3.25, z2);
    EXPECT_TRUE(same_bits(z1, z2)) << "const";
    N_VCompare(1.5, x1, z1);
    N_VCompare_Serial(1.5, x2, z2);
    EXPECT_TRUE(same_bits(z1, z2)) << "compare";
    N_VConst(9.0, z1);
    N_VConst_Serial(9.0, z2);
    EXPECT_EQ(N_VInvTest(x1, z1), N_VInvTest_Serial(x2, z2));
    EXPECT_EQ(N_VInvTest(x1, z1), SUNFALSE);
    EXPECT_TRUE(same_bits(z1, z2)) << "invtest";
}

TEST_F(SerialKernels, Reductions_BitIdenticalExceptTheUnmaskedNorm) {
    N_Vector x1 = ours(), w1 = ours(), id1 = ours(), x2 = plain(), w2 = plain(), id2 = plain();
    fill(x1);
    fill(w1, 0.1, 2.0);
    for (std::size_t i = 0; i < n; ++i) NV_Ith_S(id1, i) = i % 3 == 0 ? 0.0 : 1.0;
    copy(x1, x2);
    copy(w1, w2);
    copy(id1, id2);
    EXPECT_TRUE(same_bits(N_VDotProd(x1, w1), N_VDotProd_Serial(x2, w2)));
    EXPECT_TRUE(same_bits(N_VMaxNorm(x1), N_VMaxNorm_Serial(x2)));
    EXPECT_TRUE(same_bits(N_VMin(x1), N_VMin_Serial(x2)));
    EXPECT_TRUE(same_bits(N_VWrmsNormMask(x1, w1, id1), N_VWrmsNormMask_Serial(x2, w2, id2)));
    const double norm = N_VWrmsNorm_Serial(x2, w2);
    EXPECT_NEAR(N_VWrmsNorm(x1, w1), norm, 1e-14 * norm);
}

TEST_F(SerialKernels, FusedAndArrayKernels_BitIdentical) {
    constexpr int k = 5;
    N_Vector x1[k], y1[k], z1[k], x2[k], y2[k], z2[k];
    for (int i = 0; i < k; ++i) {
        x1[i] = ours(), y1[i] = ours(), z1[i] = ours(), x2[i] = plain(), y2[i] = plain(), z2[i] = plain();
        fill(x1[i]);
        fill(y1[i], 0.1, 2.0);
        copy(x1[i], x2[i]);
        copy(y1[i], y2[i]);
    }
    double c[k] = {1.0, -0.5, 0.25, -1.0, 3.0};
    for (int terms : {1, 3, 5}) {
        N_VLinearCombination(terms, c, x1, z1[0]);
        N_VLinearCombination_Serial(terms, c, x2, z2[0]);
        EXPECT_TRUE(same_bits(z1[0], z2[0])) << "linear combination of " << terms;
    }
    for (const auto& pair : coefficients) {
        double two[2] = {pair[0], pair[1]};
        N_VLinearCombination(2, two, x1, z1[0]);
        N_VLinearCombination_Serial(2, two, x2, z2[0]);
        EXPECT_TRUE(same_bits(z1[0], z2[0])) << "linear combination of 2, " << two[0] << ", " << two[1];
    }
    // z among the terms (IDA's z += ...): X_0 = z with c_0 = 1, and with c_0 != 1.
    for (double c0 : {1.0, 0.5}) {
        double cz[4] = {c0, 0.25, -0.75, 2.0};
        N_Vector v1[4] = {z1[1], x1[1], x1[2], x1[3]}, v2[4] = {z2[1], x2[1], x2[2], x2[3]};
        copy(y1[3], z1[1]);
        copy(y1[3], z2[1]);
        N_VLinearCombination(4, cz, v1, z1[1]);
        N_VLinearCombination_Serial(4, cz, v2, z2[1]);
        EXPECT_TRUE(same_bits(z1[1], z2[1])) << "linear combination into its first term, c0 = " << c0;
    }
    N_VScaleAddMulti(k, c, x1[0], y1, z1);
    N_VScaleAddMulti_Serial(k, c, x2[0], y2, z2);
    for (int i = 0; i < k; ++i) EXPECT_TRUE(same_bits(z1[i], z2[i])) << "scale-add-multi " << i;
    double d1[k], d2[k];
    N_VDotProdMulti(k, x1[0], y1, d1);
    N_VDotProdMulti_Serial(k, x2[0], y2, d2);
    for (int i = 0; i < k; ++i) EXPECT_TRUE(same_bits(d1[i], d2[i])) << "dot-prod-multi " << i;
    N_VWrmsNormVectorArray(k, x1, y1, d1);
    N_VWrmsNormVectorArray_Serial(k, x2, y2, d2);
    for (int i = 0; i < k; ++i) EXPECT_TRUE(same_bits(d1[i], d2[i])) << "norm array " << i;
    N_VWrmsNormMaskVectorArray(k, x1, y1, y1[1], d1);
    N_VWrmsNormMaskVectorArray_Serial(k, x2, y2, y2[1], d2);
    for (int i = 0; i < k; ++i) EXPECT_TRUE(same_bits(d1[i], d2[i])) << "masked norm array " << i;
    N_VScaleVectorArray(k, c, x1, z1);
    N_VScaleVectorArray_Serial(k, c, x2, z2);
    for (int i = 0; i < k; ++i) EXPECT_TRUE(same_bits(z1[i], z2[i])) << "scale array " << i;
    for (const auto& [a, b] : coefficients) {
        N_VLinearSumVectorArray(k, a, x1, b, y1, z1);
        N_VLinearSumVectorArray_Serial(k, a, x2, b, y2, z2);
        for (int i = 0; i < k; ++i) EXPECT_TRUE(same_bits(z1[i], z2[i])) << "linear sum array, a = " << a << ", b = " << b;
    }
    // IDA's history update: X = [phi_4, phi_3, ...], Z = [e, phi_4, phi_3, ...], X += Z in order.
    N_Vector xs1[k - 1], zs1[k - 1], xs2[k - 1], zs2[k - 1];
    for (int i = 0; i < k - 1; ++i) {
        xs1[i] = x1[k - 1 - i], zs1[i] = i == 0 ? y1[0] : x1[k - i];
        xs2[i] = x2[k - 1 - i], zs2[i] = i == 0 ? y2[0] : x2[k - i];
    }
    N_VLinearSumVectorArray(k - 1, 1.0, xs1, 1.0, zs1, xs1);
    N_VLinearSumVectorArray_Serial(k - 1, 1.0, xs2, 1.0, zs2, xs2);
    for (int i = 0; i < k; ++i) EXPECT_TRUE(same_bits(x1[i], x2[i])) << "history update " << i;
    N_VConstVectorArray(k, -2.0, z1);
    N_VConstVectorArray_Serial(k, -2.0, z2);
    for (int i = 0; i < k; ++i) EXPECT_TRUE(same_bits(z1[i], z2[i])) << "const array " << i;
}

TEST_F(SerialKernels, ClonesCarryTheKernels) {
    N_Vector clone = ours();
    EXPECT_EQ(clone->ops->nvlinearsum, mine_.get()->ops->nvlinearsum);
    EXPECT_NE(clone->ops->nvlinearsum, plain()->ops->nvlinearsum);
}

// use_max_error_norm: IDA's "WRMS" norm becomes max |x_i w_i| (over id > 0
// where masked), on the vector and its clones, and a NaN entry stays NaN.
TEST_F(SerialKernels, MaxErrorNorm_IsTheLargestWeightedEntry) {
    N_Vector x = ours(), w = ours(), id = ours();
    fill(x);
    fill(w, 0.1, 2.0);
    for (std::size_t i = 0; i < n; ++i) NV_Ith_S(id, i) = i % 3 == 0 ? 0.0 : 1.0;
    use_max_error_norm(x);
    double largest = 0.0, masked = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double a = std::fabs(NV_Ith_S(x, i) * NV_Ith_S(w, i));
        largest = std::max(largest, a);
        if (i % 3 != 0) masked = std::max(masked, a);
    }
    EXPECT_EQ(N_VWrmsNorm(x, w), largest);
    EXPECT_EQ(N_VWrmsNormMask(x, w, id), masked);
    N_Vector clone = N_VClone(x);
    copy(x, clone);
    EXPECT_EQ(N_VWrmsNorm(clone, w), largest);
    N_Vector vectors[2] = {x, clone};
    N_Vector weights[2] = {w, w};
    double norms[2] = {0, 0};
    ASSERT_EQ(N_VWrmsNormVectorArray(2, vectors, weights, norms), 0);
    EXPECT_EQ(norms[0], largest);
    EXPECT_EQ(norms[1], largest);
    NV_Ith_S(clone, n - 1) = std::nan("");
    EXPECT_TRUE(std::isnan(N_VWrmsNorm(clone, w)));
    NV_Ith_S(clone, n - 1) = 0.0;
    NV_Ith_S(clone, 4) = std::nan("");  // 4 % 3 != 0: inside the mask
    EXPECT_TRUE(std::isnan(N_VWrmsNormMask(clone, w, id)));
    N_VDestroy(clone);
    // A vector without it keeps the RMS norm.
    N_Vector rms = ours();
    copy(x, rms);
    EXPECT_LT(N_VWrmsNorm(rms, w), largest);
}

}  // namespace
}  // namespace gravelsim::sundials
