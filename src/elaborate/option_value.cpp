#include "option_value.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "gravelsim/expr/number.hpp"

namespace gravelsim {

netlist::Value option_number_text(const netlist::Value& value, std::string_view option, Diagnostics& diags) {
    if (value.braced) return value;
    const std::string& text = value.text;
    auto non_ascii = std::find_if(text.begin(), text.end(), [](char c) { return static_cast<unsigned char>(c) >= 0x80; });
    if (non_ascii == text.end() || non_ascii == text.begin()) return value;
    const auto at = static_cast<std::size_t>(non_ascii - text.begin());
    const std::string number = text.substr(0, at);
    if (!expr::parse_spice_number(number)) return value;
    const std::string rest = text.substr(at);
    diags.warning(value.loc.advanced(static_cast<std::uint32_t>(at), static_cast<std::uint32_t>(rest.size())),
                  fmt::format("option '{}': '{}' after the number is not read (ngspice 39 reads {} alone and drops "
                              "it); write {}={}",
                              option, rest, number, option, number));
    netlist::Value cut = value;
    cut.text = number;
    cut.loc.length = static_cast<std::uint32_t>(at);
    return cut;
}

}  // namespace gravelsim
