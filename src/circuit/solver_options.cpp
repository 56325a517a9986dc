#include <cmath>

#include <fmt/format.h>

#include "gravelsim/circuit/analysis_spec.hpp"

namespace gravelsim {
namespace {

// Counts convert to integers: a fraction or 1e30 would not survive the conversion.
constexpr double max_count_option = 1e15;

bool is_count_option(std::string_view key) {
    return key == "maxsteps" || key == "maxrows" || key == "itl1" || key == "gminsteps" || key == "srcsteps";
}

double* real_option(SolverOptions& o, std::string_view key) {
    return key == "reltol" ? &o.reltol : key == "abstol" ? &o.abstol : key == "vntol" ? &o.vntol
                                       : key == "gmin"   ? &o.gmin
                                                         : nullptr;
}

}  // namespace

bool is_solver_option(std::string_view key) {
    SolverOptions probe;
    return is_count_option(key) || real_option(probe, key) != nullptr;
}

std::string set_solver_option(SolverOptions& o, std::string_view key, double value) {
    if (!(value > 0)) return fmt::format("option '{}' must be positive", key);
    if (double* target = real_option(o, key)) {
        *target = value;
        if (key == "abstol") o.abstol_given = true;
        return {};
    }
    if (value != std::floor(value) || value > max_count_option)
        return fmt::format("option '{}' must be a whole number no larger than {:g}", key, max_count_option);
    if (key == "maxsteps") {
        o.max_steps = static_cast<long>(value);
        o.max_steps_given = true;
    } else if (key == "itl1") {
        o.itl1 = static_cast<long>(value);
    } else if (key == "gminsteps") {
        o.gmin_steps = static_cast<long>(value);
    } else if (key == "srcsteps") {
        o.src_steps = static_cast<long>(value);
    } else {
        o.max_rows = static_cast<std::size_t>(value);
    }
    return {};
}

}  // namespace gravelsim
