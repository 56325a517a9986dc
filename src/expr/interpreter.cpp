#include "interpreter.hpp"

#include <cmath>
#include <limits>

#include "builtins.hpp"

namespace gravelsim::expr::detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double truth(bool b) { return b ? 1.0 : 0.0; }

}  // namespace

double execute(std::span<const Program::Op> ops, std::span<const double> probe_values, double* stack) {
    using Code = Program::Op::Code;
    const auto table = builtins();
    std::size_t top = 0;  // values on the stack; stack[top - 1] is the top
    for (const Program::Op& op : ops) {
        switch (op.code) {
            case Code::constant: stack[top++] = op.value; break;
            case Code::probe: stack[top++] = op.index < probe_values.size() ? probe_values[op.index] : kNaN; break;
            case Code::neg: stack[top - 1] = -stack[top - 1]; break;
            case Code::not_: stack[top - 1] = truth(stack[top - 1] == 0.0); break;
            case Code::call1: stack[top - 1] = table[op.index].unary(stack[top - 1]); break;
            case Code::select:
                // Pushed in order c, a, b.
                top -= 2;
                stack[top - 1] = stack[top - 1] != 0.0 ? stack[top] : stack[top + 1];
                break;
            default: {
                --top;
                double& a = stack[top - 1];
                const double b = stack[top];
                switch (op.code) {
                    case Code::add: a = a + b; break;
                    case Code::sub: a = a - b; break;
                    case Code::mul: a = a * b; break;
                    case Code::div: a = a / b; break;
                    case Code::pow: a = std::pow(a, b); break;
                    case Code::abs_pow: a = magnitude_power(std::fabs(a), b); break;
                    case Code::lt: a = truth(a < b); break;
                    case Code::le: a = truth(a <= b); break;
                    case Code::gt: a = truth(a > b); break;
                    case Code::ge: a = truth(a >= b); break;
                    case Code::eq: a = truth(a == b); break;
                    case Code::ne: a = truth(a != b); break;
                    case Code::and_: a = truth(a != 0.0 && b != 0.0); break;
                    case Code::or_: a = truth(a != 0.0 || b != 0.0); break;
                    case Code::call2: a = table[op.index].binary(a, b); break;
                    default: a = kNaN; break;
                }
                break;
            }
        }
    }
    return top == 1 ? stack[0] : kNaN;
}

std::size_t required_stack(std::span<const Program::Op> ops) {
    using Code = Program::Op::Code;
    std::size_t depth = 0;
    std::size_t deepest = 0;
    for (const Program::Op& op : ops) {
        switch (op.code) {
            case Code::constant:
            case Code::probe: ++depth; break;
            case Code::neg:
            case Code::not_:
            case Code::call1: break;
            case Code::select: depth -= 2; break;
            default: --depth; break;
        }
        if (depth > deepest) deepest = depth;
    }
    return deepest;
}

}  // namespace gravelsim::expr::detail
