#include "gravelsim/sundials/handles.hpp"

#include <idas/idas.h>

#include <cstdlib>

#include <fmt/format.h>

#include "gravelsim/sundials/serial_kernels.hpp"

namespace gravelsim::sundials {

SundialsError::SundialsError(std::string call, int flag, const std::string& detail)
    : std::runtime_error(fmt::format("{} failed ({}): {}", call, flag, detail)), call_(std::move(call)), flag_(flag) {}

void check(int flag, const char* call) {
    if (flag >= 0) return;
    const char* name = IDAGetReturnFlagName(flag);
    std::string text = name != nullptr ? name : "unknown flag";
    // IDAGetReturnFlagName returns malloc'ed memory.
    std::free(const_cast<char*>(name));
    throw SundialsError(call, flag, text);
}

Context::Context() {
    if (SUNContext_Create(nullptr, &ctx_) != 0 || ctx_ == nullptr) throw SundialsError("SUNContext_Create", -1, "no context");
}
Context::~Context() { SUNContext_Free(&ctx_); }

Vector::Vector(std::size_t length, const Context& ctx)
    : v_(check_created(N_VNew_Serial(static_cast<sunindextype>(length), ctx.get()), "N_VNew_Serial")), length_(length) {
    N_VConst(0.0, v_);
    // IDA clones its work vectors from the ones it is given, so the fused
    // kernels (one pass for a linear combination instead of one call per
    // term) carry over to all of them; on small networks this per-call
    // overhead is most of the integration time.
    if (N_VEnableFusedOps_Serial(v_, SUNTRUE) != 0) throw SundialsError("N_VEnableFusedOps_Serial", -1, "refused");
    // Clones copy the operation table, so IDA's own vectors get it too.
    install_serial_kernels(v_);
}
Vector::~Vector() { N_VDestroy(v_); }

Matrix::~Matrix() { SUNMatDestroy(m_); }
LinearSolver::~LinearSolver() { SUNLinSolFree(s_); }

IdaMemory::IdaMemory(const Context& ctx) : mem_(check_created(IDACreate(ctx.get()), "IDACreate")) {}
IdaMemory::~IdaMemory() { IDAFree(&mem_); }

}  // namespace gravelsim::sundials
