#include "sampling_warning.hpp"

#include <cstdio>
#include <string>

#include <fmt/format.h>

namespace gravelsim {

void warn_if_undersampled(std::string_view signal, double sample_rate, comfort::Weighting w) {
    const double recommended = comfort::recommended_sample_rate(w);
    if (!(sample_rate < recommended * (1.0 - comfort::uniform_step_tolerance))) return;
    // The bilinear weighting filters' worst deviation between the minimum and the recommended rate.
    const char* deviation = w == comfort::Weighting::wf ? "17" : "9";
    const std::string message =
        fmt::format("gravelsim comfort: warning: '{}' is sampled at {:.6g} Hz; below {:.6g} Hz the digital {} weighting "
                    "deviates from the standard's by up to {} % near the top of its band\n",
                    signal, sample_rate, recommended, comfort::display_name(w), deviation);
    std::fputs(message.c_str(), stderr);
}

}  // namespace gravelsim
