#include "gravelsim/sundials/serial_kernels.hpp"

#include <cmath>
#include <cstring>
#include <iterator>

// Every kernel below is the entry-wise formula of the SUNDIALS serial kernel
// it replaces. Where SUNDIALS picks a special case by the coefficients the
// replacement reproduces the rounding of that case (a == b: a*(x+y);
// a == -b: a*(x-y)); all the other special cases of N_VLinearSum (axpy, sum,
// difference, a*x+y, a*x-y) round exactly as the general a*x + b*y, because
// multiplying by 1 or -1 is exact and rounding is symmetric in sign. Sums
// (dot products, masked norms) add in index order on one sum, as SUNDIALS
// does. Aliasing of the output with an input is allowed, as in SUNDIALS:
// each entry is read before it is written.
namespace gravelsim::sundials {
namespace {

std::size_t length(N_Vector v) { return static_cast<std::size_t>(NV_LENGTH_S(v)); }
double* data(N_Vector v) { return NV_DATA_S(v); }

void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
    const std::size_t n = length(z);
    const double* xd = data(x);
    const double* yd = data(y);
    double* zd = data(z);
    if (a == b) {
        for (std::size_t i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    } else if (a == -b) {
        for (std::size_t i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    } else {
        for (std::size_t i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
    }
}

void constant(sunrealtype c, N_Vector z) {
    const std::size_t n = length(z);
    double* zd = data(z);
    for (std::size_t i = 0; i < n; ++i) zd[i] = c;
}

void product(N_Vector x, N_Vector y, N_Vector z) {
    const std::size_t n = length(z);
    const double* xd = data(x);
    const double* yd = data(y);
    double* zd = data(z);
    for (std::size_t i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void quotient(N_Vector x, N_Vector y, N_Vector z) {
    const std::size_t n = length(z);
    const double* xd = data(x);
    const double* yd = data(y);
    double* zd = data(z);
    for (std::size_t i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

// c == 1 (a copy) and c == -1 (a negation) are exact as products too.
void scale(sunrealtype c, N_Vector x, N_Vector z) {
    const std::size_t n = length(z);
    const double* xd = data(x);
    double* zd = data(z);
    if (c == 1.0) {
        if (zd != xd) std::memmove(zd, xd, n * sizeof(double));
        return;
    }
    for (std::size_t i = 0; i < n; ++i) zd[i] = c * xd[i];
}

void absolute(N_Vector x, N_Vector z) {
    const std::size_t n = length(z);
    const double* xd = data(x);
    double* zd = data(z);
    for (std::size_t i = 0; i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
    const std::size_t n = length(z);
    const double* xd = data(x);
    double* zd = data(z);
    for (std::size_t i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, sunrealtype b, N_Vector z) {
    const std::size_t n = length(z);
    const double* xd = data(x);
    double* zd = data(z);
    for (std::size_t i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

sunrealtype dot_product(N_Vector x, N_Vector y) {
    const std::size_t n = length(x);
    const double* xd = data(x);
    const double* yd = data(y);
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += xd[i] * yd[i];
    return sum;
}

sunrealtype max_norm(N_Vector x) {
    const std::size_t n = length(x);
    const double* xd = data(x);
    double largest = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double v = std::abs(xd[i]);
        if (v > largest) largest = v;
    }
    return largest;
}

sunrealtype minimum(N_Vector x) {
    const std::size_t n = length(x);
    const double* xd = data(x);
    double smallest = xd[0];
    for (std::size_t i = 1; i < n; ++i)
        if (xd[i] < smallest) smallest = xd[i];
    return smallest;
}

void compare(sunrealtype c, N_Vector x, N_Vector z) {
    const std::size_t n = length(z);
    const double* xd = data(x);
    double* zd = data(z);
    for (std::size_t i = 0; i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}

// z = 1/x where x != 0; false (those entries of z untouched) if any x is 0.
sunbooleantype inverse_test(N_Vector x, N_Vector z) {
    const std::size_t n = length(z);
    const double* xd = data(x);
    double* zd = data(z);
    bool no_zero = true;
    for (std::size_t i = 0; i < n; ++i) {
        if (xd[i] == 0.0) no_zero = false;
        else zd[i] = 1.0 / xd[i];
    }
    return no_zero ? SUNTRUE : SUNFALSE;
}

// sum over id > 0 of (x w)^2, on one sum in index order.
sunrealtype masked_square_sum(N_Vector x, N_Vector w, N_Vector id) {
    const std::size_t n = length(x);
    const double* xd = data(x);
    const double* wd = data(w);
    const double* idd = data(id);
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        if (idd[i] > 0.0) {
            const double p = xd[i] * wd[i];
            sum += p * p;
        }
    }
    return sum;
}

sunrealtype masked_rms_norm(N_Vector x, N_Vector w, N_Vector id) {
    return std::sqrt(masked_square_sum(x, w, id) / static_cast<double>(length(x)));
}

// sum of (x w)^2 on one sum in index order: what SUNDIALS' vector-array
// norm does for more than one vector.
double sequential_square_sum(N_Vector x, N_Vector w) {
    const std::size_t n = length(x);
    const double* xd = data(x);
    const double* wd = data(w);
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double p = xd[i] * wd[i];
        sum += p * p;
    }
    return sum;
}

// sum_j (x_j w_j)^2 with four independent partial sums. SUNDIALS' serial
// kernel adds every term onto one running sum, so each addition waits for
// the previous one; IDA takes a dozen weighted norms per step, which made
// this loop a quarter of the run time of a 10^4-mass chain. Only the
// rounding of the sum changes, far below what a step-size decision reads.
sunrealtype weighted_square_sum(N_Vector x, N_Vector w) {
    const auto n = length(x);
    const double* xd = data(x);
    const double* wd = data(w);
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    std::size_t j = 0;
    for (; j + 4 <= n; j += 4) {
        const double a = xd[j] * wd[j], b = xd[j + 1] * wd[j + 1];
        const double c = xd[j + 2] * wd[j + 2], d = xd[j + 3] * wd[j + 3];
        s0 += a * a;
        s1 += b * b;
        s2 += c * c;
        s3 += d * d;
    }
    for (; j < n; ++j) {
        const double a = xd[j] * wd[j];
        s0 += a * a;
    }
    return (s0 + s1) + (s2 + s3);
}

sunrealtype weighted_rms_norm(N_Vector x, N_Vector w) {
    return std::sqrt(weighted_square_sum(x, w) / static_cast<double>(length(x)));
}

// z = sum_i c_i X_i in one pass over the vectors, for a fixed number of
// terms so that the loop over the entries is unrolled and vectorised (with
// the count known only at run time it was one entry at a time, every entry
// waiting on its chain of additions). Each entry is computed with the same
// operations in the same order as SUNDIALS' kernel (c_0 x_0, then + c_i
// x_i; z += ... when X_0 is z with c_0 = 1), so results are bit for bit the
// same; SUNDIALS makes one pass per term, reading and writing z each time.
template <std::size_t Terms>
void combine(const double* coefficients, const double* const* x, double* z, std::size_t n, bool accumulate) {
    double c[Terms];
    const double* xd[Terms];
    for (std::size_t i = 0; i < Terms; ++i) c[i] = coefficients[i], xd[i] = x[i];
    if (accumulate) {
        for (std::size_t j = 0; j < n; ++j) {
            double v = z[j];
            for (std::size_t i = 1; i < Terms; ++i) v += c[i] * xd[i][j];
            z[j] = v;
        }
        return;
    }
    for (std::size_t j = 0; j < n; ++j) {
        double v = c[0] * xd[0][j];
        for (std::size_t i = 1; i < Terms; ++i) v += c[i] * xd[i][j];
        z[j] = v;
    }
}

int linear_combination(int nvec, sunrealtype* c, N_Vector* x, N_Vector z) {
    if (nvec < 1) return -1;
    const auto n = length(z);
    double* zd = data(z);
    const double* xd[8];
    const auto terms = static_cast<std::size_t>(nvec);
    if (terms > std::size(xd)) {
        // More history vectors than IDA ever keeps: term by term.
        scale(c[0], x[0], z);
        for (std::size_t i = 1; i < terms; ++i) linear_sum(1.0, z, c[i], x[i], z);
        return 0;
    }
    // One and two terms are N_VScale and N_VLinearSum in SUNDIALS (with
    // their own rounding for c_0 = +-c_1).
    if (terms == 1) {
        scale(c[0], x[0], z);
        return 0;
    }
    if (terms == 2) {
        linear_sum(c[0], x[0], c[1], x[1], z);
        return 0;
    }
    for (std::size_t i = 0; i < terms; ++i) xd[i] = data(x[i]);
    const bool accumulate = x[0] == z && c[0] == 1.0;
    switch (terms) {
        case 3: combine<3>(c, xd, zd, n, accumulate); break;
        case 4: combine<4>(c, xd, zd, n, accumulate); break;
        case 5: combine<5>(c, xd, zd, n, accumulate); break;
        case 6: combine<6>(c, xd, zd, n, accumulate); break;
        case 7: combine<7>(c, xd, zd, n, accumulate); break;
        default: combine<8>(c, xd, zd, n, accumulate); break;
    }
    return 0;
}

// Z_i = a_i x + Y_i (for a_i = +-1 SUNDIALS' x + y and y - x round alike).
int scale_add_multi(int nvec, sunrealtype* a, N_Vector x, N_Vector* y, N_Vector* z) {
    if (nvec < 1) return -1;
    const std::size_t n = length(x);
    const double* xd = data(x);
    for (int k = 0; k < nvec; ++k) {
        const double ak = a[k];
        const double* yd = data(y[k]);
        double* zd = data(z[k]);
        for (std::size_t i = 0; i < n; ++i) zd[i] = ak * xd[i] + yd[i];
    }
    return 0;
}

int dot_product_multi(int nvec, N_Vector x, N_Vector* y, sunrealtype* d) {
    if (nvec < 1) return -1;
    for (int k = 0; k < nvec; ++k) d[k] = dot_product(x, y[k]);
    return 0;
}

// Vector by vector in order: IDA's history update passes Z_i = X_{i-1}, which
// must already hold its new value (phi_k += e, then phi_{k-1} += phi_k, ...).
int linear_sum_array(int nvec, sunrealtype a, N_Vector* x, sunrealtype b, N_Vector* y, N_Vector* z) {
    if (nvec < 1) return -1;
    for (int k = 0; k < nvec; ++k) linear_sum(a, x[k], b, y[k], z[k]);
    return 0;
}

int scale_array(int nvec, sunrealtype* c, N_Vector* x, N_Vector* z) {
    if (nvec < 1) return -1;
    for (int k = 0; k < nvec; ++k) scale(c[k], x[k], z[k]);
    return 0;
}

int constant_array(int nvec, sunrealtype c, N_Vector* z) {
    if (nvec < 1) return -1;
    for (int k = 0; k < nvec; ++k) constant(c, z[k]);
    return 0;
}

// One vector goes through N_VWrmsNorm (the partial sums above), several
// through one sequential sum each: as SUNDIALS' kernel does.
int rms_norm_array(int nvec, N_Vector* x, N_Vector* w, sunrealtype* norms) {
    if (nvec < 1) return -1;
    if (nvec == 1) {
        norms[0] = weighted_rms_norm(x[0], w[0]);
        return 0;
    }
    for (int k = 0; k < nvec; ++k)
        norms[k] = std::sqrt(sequential_square_sum(x[k], w[k]) / static_cast<double>(length(x[k])));
    return 0;
}

int masked_rms_norm_array(int nvec, N_Vector* x, N_Vector* w, N_Vector id, sunrealtype* norms) {
    if (nvec < 1) return -1;
    for (int k = 0; k < nvec; ++k) norms[k] = masked_rms_norm(x[k], w[k], id);
    return 0;
}

// max_j |x_j w_j| over the entries (id > 0 where masked): the error norm
// of use_max_error_norm.
double weighted_max(N_Vector x, N_Vector w, const double* id) {
    const std::size_t n = length(x);
    const double* xd = data(x);
    const double* wd = data(w);
    // Two running maxima and no branch in the unmasked loop, so it
    // vectorises; std::max drops a NaN, so a sum beside them keeps it (the
    // RMS norm it replaces is NaN then, and IDA must see that).
    double m0 = 0.0, m1 = 0.0, total = 0.0;
    std::size_t i = 0;
    if (id == nullptr) {
        for (; i + 2 <= n; i += 2) {
            const double a = std::fabs(xd[i] * wd[i]), b = std::fabs(xd[i + 1] * wd[i + 1]);
            m0 = std::max(m0, a);
            m1 = std::max(m1, b);
            total += a + b;
        }
    }
    for (; i < n; ++i) {
        if (id != nullptr && !(id[i] > 0.0)) continue;
        const double a = std::fabs(xd[i] * wd[i]);
        m0 = std::max(m0, a);
        total += a;
    }
    return std::isnan(total) ? total : std::max(m0, m1);
}

sunrealtype weighted_max_norm(N_Vector x, N_Vector w) { return weighted_max(x, w, nullptr); }
sunrealtype masked_max_norm(N_Vector x, N_Vector w, N_Vector id) { return weighted_max(x, w, data(id)); }

int max_norm_array(int nvec, N_Vector* x, N_Vector* w, sunrealtype* norms) {
    if (nvec < 1) return -1;
    for (int k = 0; k < nvec; ++k) norms[k] = weighted_max(x[k], w[k], nullptr);
    return 0;
}

int masked_max_norm_array(int nvec, N_Vector* x, N_Vector* w, N_Vector id, sunrealtype* norms) {
    if (nvec < 1) return -1;
    for (int k = 0; k < nvec; ++k) norms[k] = weighted_max(x[k], w[k], data(id));
    return 0;
}

}  // namespace

void install_serial_kernels(N_Vector v) {
    N_Vector_Ops ops = v->ops;
    ops->nvlinearsum = linear_sum;
    ops->nvconst = constant;
    ops->nvprod = product;
    ops->nvdiv = quotient;
    ops->nvscale = scale;
    ops->nvabs = absolute;
    ops->nvinv = inverse;
    ops->nvaddconst = add_constant;
    ops->nvdotprod = dot_product;
    ops->nvmaxnorm = max_norm;
    ops->nvwrmsnorm = weighted_rms_norm;
    ops->nvwrmsnormmask = masked_rms_norm;
    ops->nvmin = minimum;
    ops->nvcompare = compare;
    ops->nvinvtest = inverse_test;
    ops->nvlinearcombination = linear_combination;
    ops->nvscaleaddmulti = scale_add_multi;
    ops->nvdotprodmulti = dot_product_multi;
    ops->nvlinearsumvectorarray = linear_sum_array;
    ops->nvscalevectorarray = scale_array;
    ops->nvconstvectorarray = constant_array;
    ops->nvwrmsnormvectorarray = rms_norm_array;
    ops->nvwrmsnormmaskvectorarray = masked_rms_norm_array;
    ops->nvdotprodlocal = dot_product;
    ops->nvmaxnormlocal = max_norm;
    ops->nvminlocal = minimum;
    ops->nvinvtestlocal = inverse_test;
    ops->nvwsqrsumlocal = weighted_square_sum;
    ops->nvwsqrsummasklocal = masked_square_sum;
}

void use_max_error_norm(N_Vector v) {
    N_Vector_Ops ops = v->ops;
    ops->nvwrmsnorm = weighted_max_norm;
    ops->nvwrmsnormmask = masked_max_norm;
    ops->nvwrmsnormvectorarray = max_norm_array;
    ops->nvwrmsnormmaskvectorarray = masked_max_norm_array;
}

}  // namespace gravelsim::sundials
