#pragma once
// The units a gravelsim FMU declares (modelDescription's UnitDefinitions,
// the same XML in FMI 2.0 and 3.0): each SI unit a variable may carry, by
// its exponents of the base units.
#include <string>
#include <string_view>
#include <vector>

namespace gravelsim::fmi {

// Whether the unit is one this table can declare ("N/m", "m/s2", ...). A
// variable whose unit is not is declared without one.
bool declarable_unit(std::string_view unit);

// <UnitDefinitions> with one <Unit> for each of `units` (declarable,
// without repeats, in that order); empty for none.
std::string unit_definitions_xml(const std::vector<std::string>& units);

}  // namespace gravelsim::fmi
