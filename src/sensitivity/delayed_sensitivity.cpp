#include "delayed_sensitivity.hpp"

namespace gravelsim {

DelayedSensitivity::DelayedSensitivity(std::string name, const Element& line, const LinearSignal& sense, double delay,
                                       Unknown offset)
    : Element(std::move(name), line.loc()), delay_(delay) {
    for (const auto& [u, c] : sense.terms) sense_.terms.emplace_back(u == ground ? ground : u + offset, c);
}

}  // namespace gravelsim
