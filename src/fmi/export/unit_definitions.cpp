#include "unit_definitions.hpp"

#include <array>
#include <utility>

#include <fmt/format.h>

namespace gravelsim::fmi {
namespace {

struct SiUnit {
    std::string_view name;
    int kg, m, s, A, rad;
};

// Card units (docs/netlist.md's keyword cards) and what probes measure
// (include/gravelsim/circuit/quantity.hpp). A card may spell a unit two
// ways; the first spelling is the one noted, so only it appears here.
constexpr std::array<SiUnit, 22> units{{
    {"1", 0, 0, 0, 0, 0},       {"s", 0, 0, 1, 0, 0},       {"m", 0, 1, 0, 0, 0},
    {"m/s", 0, 1, -1, 0, 0},    {"m/s2", 0, 1, -2, 0, 0},   {"rad", 0, 0, 0, 0, 1},
    {"rad/s", 0, 0, -1, 0, 1},  {"rad/s2", 0, 0, -2, 0, 1}, {"kg", 1, 0, 0, 0, 0},
    {"kg*m2", 1, 2, 0, 0, 0},   {"N", 1, 1, -2, 0, 0},      {"N/m", 1, 0, -2, 0, 0},
    {"N*s/m", 1, 0, -1, 0, 0},  {"N*m", 1, 2, -2, 0, 0},    {"N*m/rad", 1, 2, -2, 0, -1},
    {"W", 1, 2, -3, 0, 0},      {"J", 1, 2, -2, 0, 0},      {"V", 1, 2, -3, -1, 0},
    {"A", 0, 0, 0, 1, 0},       {"Wb", 1, 2, -2, -1, 0},    {"V/s", 1, 2, -4, -1, 0},
    {"Hz", 0, 0, -1, 0, 0},
}};

const SiUnit* find(std::string_view name) {
    for (const auto& u : units)
        if (u.name == name) return &u;
    return nullptr;
}

std::string base_unit_xml(const SiUnit& u) {
    std::string attributes;
    const std::array<std::pair<const char*, int>, 5> exponents{{{"kg", u.kg}, {"m", u.m}, {"s", u.s}, {"A", u.A}, {"rad", u.rad}}};
    for (const auto& [key, exponent] : exponents)
        if (exponent != 0) attributes += fmt::format(" {}=\"{}\"", key, exponent);
    return attributes.empty() ? std::string() : fmt::format("<BaseUnit{}/>", attributes);
}

}  // namespace

bool declarable_unit(std::string_view unit) { return find(unit) != nullptr; }

std::string unit_definitions_xml(const std::vector<std::string>& names) {
    std::string xml;
    std::vector<std::string_view> written;
    for (const auto& name : names) {
        const SiUnit* u = find(name);
        if (u == nullptr) continue;
        bool seen = false;
        for (auto w : written) seen = seen || w == u->name;
        if (seen) continue;
        written.push_back(u->name);
        const std::string base = base_unit_xml(*u);
        xml += base.empty() ? fmt::format("    <Unit name=\"{}\"/>\n", u->name)
                            : fmt::format("    <Unit name=\"{}\">{}</Unit>\n", u->name, base);
    }
    return xml.empty() ? xml : "  <UnitDefinitions>\n" + xml + "  </UnitDefinitions>\n";
}

}  // namespace gravelsim::fmi
