#include "variable_labels.hpp"

#include <string_view>

#include "gravelsim/netlist/inline_comment.hpp"

namespace gravelsim::api::detail {
namespace {

std::string comment_at(const SourceManager& sources, SourceLoc loc) {
    if (!loc.valid() || loc.file == 0) return {};
    return netlist::inline_comment(sources.line(loc.file, loc.line));
}

// An independent source's value, by its card: a voltage or current source
// in a mechanical network is a velocity or a force, as the analogy reads it.
std::string source_unit(std::string_view kind, bool mechanical) {
    if (kind == "force source") return "N";
    if (kind == "velocity source") return "m/s";
    if (kind == "displacement source" || kind == "road force") return "m";  // a height; the road force pushes k y
    if (kind == "voltage source") return mechanical ? "m/s" : "V";
    if (kind == "current source") return mechanical ? "N" : "A";
    return {};
}

// What the time integral of a quantity measures; unknown where it is none
// of the quantities (a force's impulse, a displacement's m*s).
Quantity integral_of(Quantity quantity) {
    switch (quantity) {
    case Quantity::velocity: return Quantity::displacement;
    case Quantity::acceleration: return Quantity::velocity;
    case Quantity::angular_velocity: return Quantity::angle;
    case Quantity::angular_acceleration: return Quantity::angular_velocity;
    case Quantity::power: return Quantity::energy;
    case Quantity::ratio: return Quantity::time;  // contact(): the time in contact
    default: return Quantity::unknown;
    }
}

}  // namespace

Label parameter_label(const Circuit& circuit, const SourceManager& sources, const Circuit::ParameterValue& parameter) {
    Label label{.unit = {}, .description = comment_at(sources, parameter.loc)};
    bool agreed = true;
    for (const CardValue& value : circuit.notes.card_values) {
        const bool only_this = value.origins.size() == 1 && value.origins.front().name == parameter.name &&
                               value.value == parameter.value && !value.unit.empty();
        if (!only_this) continue;
        if (label.unit.empty() && agreed) label.unit = value.unit;
        else if (label.unit != value.unit) agreed = false;
    }
    if (!agreed) label.unit.clear();
    return label;
}

Label input_label(const Circuit& circuit, const SourceManager& sources, const Element& source) {
    return {.unit = source_unit(source.kind(), circuit.notes.mechanical), .description = comment_at(sources, source.loc())};
}

Label output_label(const Circuit& circuit, const SourceManager& sources, const OutputColumn& column) {
    return {.unit = std::string(unit_of(column.quantity, circuit.notes.mechanical)),
            .description = comment_at(sources, column.loc)};
}

Label measurement_label(const Circuit& circuit, const SourceManager& sources, const Measurement& measurement) {
    std::string description = comment_at(sources, measurement.loc);
    if (description.empty()) description = ".meas tran " + measurement.name + ": its running value over the run so far";
    using Kind = Measurement::Kind;
    // VDV's m/s^1.75 and SEAT's % are no units an FMU declares; a crest
    // factor is a ratio; a total value is m/s2 whatever its axes (the
    // standard's k of a rotation is in m/rad).
    const Quantity measured = measurement.kind == Kind::integ                                  ? integral_of(measurement.quantity)
                              : measurement.kind == Kind::vdv || measurement.kind == Kind::seat ? Quantity::unknown
                              : measurement.kind == Kind::crest                                ? Quantity::ratio
                              : measurement.kind == Kind::vtv                                  ? Quantity::acceleration
                                                                                               : measurement.quantity;
    return {.unit = std::string(unit_of(measured, circuit.notes.mechanical)), .description = std::move(description)};
}

}  // namespace gravelsim::api::detail
