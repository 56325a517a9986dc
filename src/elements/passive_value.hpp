#pragma once
// Internal to src/elements: the value of an R, C or L card, in every form
// ngspice reads: positional or as a keyword (R=1k), from a .model R/C/L (its
// default value, or the geometric forms with L= and W=), adjusted by the
// temperature coefficients, then scale= and m=.
#include <optional>

#include "gravelsim/elements/build_context.hpp"

namespace gravelsim::elements {

enum class PassiveKind { resistor, capacitor, inductor };

struct TwoTerminal {
    Unknown a, b;
    double value;
    // A resistor's ac= (its resistance in .ac alone), with the same
    // temperature, scale= and m= factors as the value.
    std::optional<double> ac_value;
};

// Reads the nodes and the value; the caller reads its own options (IC=) and
// finishes the card with passive_options(kind) among the known ones.
std::optional<TwoTerminal> read_two_terminal(CardReader& reader, PassiveKind kind);

// The options read_two_terminal consumes, for CardReader::finish.
std::vector<std::string> passive_options(PassiveKind kind);

}  // namespace gravelsim::elements
