#pragma once
// The one warning every `gravelsim comfort` mode gives for a record sampled
// fast enough to evaluate but too slowly for the digital weighting to follow
// the standard's near the top of its band.
#include <string_view>

#include "gravelsim/comfort/iso2631.hpp"

namespace gravelsim {

// On stderr, where `sample_rate` (Hz) is below comfort::recommended_sample_rate(w).
void warn_if_undersampled(std::string_view signal, double sample_rate, comfort::Weighting w);

}  // namespace gravelsim
