#include "gravelsim/circuit/quantity.hpp"

namespace gravelsim {

std::string_view unit_of(Quantity quantity, bool mechanical) {
    switch (quantity) {
    case Quantity::unknown: return {};
    case Quantity::velocity: return mechanical ? "m/s" : "V";
    case Quantity::force: return mechanical ? "N" : "A";
    // The analogue of a displacement is a flux linkage, of an acceleration a voltage's rate.
    case Quantity::displacement: return mechanical ? "m" : "Wb";
    case Quantity::acceleration: return mechanical ? "m/s2" : "V/s";
    case Quantity::angular_velocity: return "rad/s";
    case Quantity::angle: return "rad";
    case Quantity::angular_acceleration: return "rad/s2";
    case Quantity::power: return "W";
    case Quantity::energy: return "J";
    case Quantity::ratio: return "1";
    case Quantity::time: return "s";
    }
    return {};
}

Quantity probe_quantity(std::string_view function, bool angular) {
    if (function == "v") return angular ? Quantity::angular_velocity : Quantity::velocity;
    if (function == "x") return angular ? Quantity::angle : Quantity::displacement;
    if (function == "a") return angular ? Quantity::angular_acceleration : Quantity::acceleration;
    if (function == "i") return Quantity::force;
    if (function == "p" || function == "w") return Quantity::power;
    if (function == "e") return Quantity::energy;
    if (function == "contact") return Quantity::ratio;
    if (function == "airtime") return Quantity::time;
    return Quantity::unknown;
}

}  // namespace gravelsim
