#pragma once
// Internal to src/circuit: the argument handling both waveform files share
// (waveform.cpp: SIN PULSE PWL; exp_sffm_waveforms.cpp: EXP SFFM).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace gravelsim::waveform_args {

// Arguments as the user wrote them, so messages show the card, not our
// defaulted values.
inline std::string describe_call(const char* name, const std::vector<double>& args) {
    std::string out = name;
    out += '(';
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (i > 0) out += ' ';
        out += fmt::format("{}", args[i]);
    }
    out += ')';
    return out;
}

inline double arg_or(const std::vector<double>& args, std::size_t index, double fallback) {
    return index < args.size() ? args[index] : fallback;
}

// ngspice treats an explicit 0 like an omitted value for these parameters.
inline double nonzero_arg_or(const std::vector<double>& args, std::size_t index, double fallback) {
    return index < args.size() && args[index] != 0.0 ? args[index] : fallback;
}

inline void keep_within(std::vector<double>& times, double tstart, double tstop) {
    std::erase_if(times, [&](double t) { return t < tstart || t > tstop; });
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
}

inline std::string check_counts(const char* name, const std::vector<double>& args, std::size_t min_count,
                                std::size_t max_count, const char* names) {
    if (args.size() < min_count)
        return fmt::format("{} needs at least {} values ({}), got {}", name, min_count, names, args.size());
    if (args.size() > max_count)
        return fmt::format("{} takes at most {} values ({}), got {}", name, max_count, names, args.size());
    return {};
}

inline std::string check_finite(const char* name, const std::vector<double>& args) {
    for (std::size_t i = 0; i < args.size(); ++i)
        if (!std::isfinite(args[i])) return fmt::format("{} value {} is not a finite number ({})", name, i + 1, args[i]);
    return {};
}

}  // namespace gravelsim::waveform_args
