// ngspice's M= on an X instance (multiplicity): each element of the
// instance, the instances nested in it included, that has an m of its own
// in ngspice 39 (R, C, L, G, F, I, D and the semiconductor devices) takes
// the instance's m, so the instance behaves as m copies in parallel. B, S,
// W, E, H, V and K have no m in ngspice and are left as written, one copy.
// Measured with ngspice 39 on one instance of each: m=3 triples the current
// of R, C, L, G, F, I and D and leaves B's and S's alone; an element's own
// m=2 is replaced by the instance's 3, not multiplied; an m= on an instance
// inside a subcircuit is ignored, or stops ngspice ("Mismatch: 0 formal but
// 1 actual params"). Those two are refused here rather than guessed.
#include <cmath>

#include <fmt/format.h>

#include "elaborator_impl.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim {

namespace {

std::string instance_path(const std::string& prefix) { return prefix.substr(0, prefix.size() - 1); }

}  // namespace

std::optional<double> Elaborator::instance_multiplicity(const netlist::Item* m_item, bool nested) {
    if (m_item == nullptr) return 1.0;
    if (nested) {
        diags_.error(m_item->name_loc, "m= on an instance inside a subcircuit is not applied by ngspice 39 (it is "
                                       "ignored, or ngspice stops with 'Mismatch: 0 formal but 1 actual params'); "
                                       "write m= on the top-level instance, which multiplies every level below it");
        return std::nullopt;
    }
    std::optional<double> m = evaluate(m_item->value);
    if (!m) return std::nullopt;
    if (!(*m > 0) || !std::isfinite(*m)) {
        diags_.error(m_item->value.loc, fmt::format("m= on a subcircuit instance is the number of copies in parallel "
                                                    "and must be positive, got {}",
                                                    *m));
        return std::nullopt;
    }
    return m;
}

bool Elaborator::accepts_multiplicity(const ElementKind& kind, const netlist::ElementCard& card) {
    const std::string_view key = kind.key;
    const std::string name = kind.keyword && !card.items.empty() ? card.items[0].value.text : card.name;
    const std::string path = instance_path(frame_->prefix);
    // Scaled by their builders, unless they have an m of their own.
    if (key == "r" || key == "c" || key == "l" || key == "g" || key == "f") {
        for (const auto& item : card.items) {
            if (item.kind != netlist::Item::Kind::assignment || item.key_is_call || !iequals(item.name, "m")) continue;
            diags_.error(item.name_loc, fmt::format("{}: ngspice 39 replaces this element's own m= by the m={:g} of "
                                                    "instance {} (it does not multiply them); write the element for "
                                                    "the copies meant and drop one of the two",
                                                    qualified(name), frame_->multiplicity, path));
            return false;
        }
        return true;
    }
    // Without an m in ngspice: a source of a voltage has no parallel copies, and
    // K couples the (scaled) inductors by the same coefficient.
    if (key == "e" || key == "h" || key == "v" || key == "k") return true;
    if (key == "b" || key == "s" || key == "w") {
        diags_.warning(card.loc, fmt::format("{}: ngspice 39 does not multiply a{} by the m={:g} of instance {}, and "
                                             "neither does gravelsim: it stays one copy (write the multiplied law on "
                                             "the card if copies are meant)",
                                             qualified(name), key == "b" ? " B source" : key == "s" ? "n S switch" : " W switch",
                                             frame_->multiplicity, path));
        return true;
    }
    const char* hint = key == "i" ? "write the current m times larger"
                       : key == "d" ? "write the diode's area m times larger"
                                    : "write the element's value for m copies";
    diags_.error(card.loc, fmt::format("{}: instance {} has m={:g}, which ngspice 39 applies as {} copies of this "
                                       "element in parallel; gravelsim does not multiply '{}' elements: {}, or drop m= "
                                       "from the instance",
                                       qualified(name), path, frame_->multiplicity, frame_->multiplicity,
                                       kind.keyword ? std::string(key) : to_upper(std::string(key)), hint));
    return false;
}

}  // namespace gravelsim
