#pragma once
// Internal to the expression module: the stack machine shared by
// Program::evaluate and by constant folding, so both agree bit for bit.
#include <cstddef>
#include <span>

#include "gravelsim/expr/expr.hpp"

namespace gravelsim::expr::detail {

// Runs `ops` on `stack`, which must hold at least required_stack(ops) values.
// A probe slot outside `probe_values` reads as NaN rather than out of bounds.
// With `switching` (switching_count(ops) values), also writes the switching
// functions of the program's non-smooth operations, in program order: a - b
// of a comparison, each operand of and/or/not, the condition of ?:, and the
// builtins' own (Builtin::switching).
double execute(std::span<const Program::Op> ops, std::span<const double> probe_values, double* stack,
               double* switching = nullptr);

// pwl(x, points) of ngspice: linear between the (x_k, y_k), straight on
// with the end segments' slopes outside them; `points` holds x1 y1 x2 y2 ...
// (count >= 2 pairs, abscissae increasing). `slope` gets d/dx.
double piecewise_linear(double x, const double* points, std::size_t count, double* slope = nullptr);

// execute() for `count` instances at once, column-wise (Program::evaluate_batch).
void execute_batch(std::span<const Program::Op> ops, std::span<const double> probe_columns, std::size_t count,
                   double* stack, double* out);

// How many switching functions execute writes for `ops`.
std::size_t switching_count(std::span<const Program::Op> ops);

// The deepest stack `ops` reach.
std::size_t required_stack(std::span<const Program::Op> ops);

}  // namespace gravelsim::expr::detail
