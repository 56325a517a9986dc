#include "written_call.hpp"

#include <cctype>

namespace gravelsim {

std::optional<WrittenCall> split_written_call(const netlist::Value& v) {
    if (v.braced) return std::nullopt;
    const std::string& t = v.text;
    const auto open = t.find('(');
    if (open == std::string::npos || open == 0 || t.back() != ')') return std::nullopt;
    WrittenCall call{t.substr(0, open), {}, v.loc.advanced(0, static_cast<std::uint32_t>(open))};
    for (char c : call.function)
        if (!std::isalpha(static_cast<unsigned char>(c))) return std::nullopt;
    const std::string inside = t.substr(open + 1, t.size() - open - 2);
    std::size_t start = 0;
    for (std::size_t i = 0; i <= inside.size(); ++i) {
        if (i < inside.size() && inside[i] != ',' && inside[i] != ' ') continue;
        if (i > start)
            call.args.push_back(netlist::Value{inside.substr(start, i - start),
                                               v.loc.advanced(static_cast<std::uint32_t>(open + 1 + start),
                                                              static_cast<std::uint32_t>(i - start)),
                                               false});
        start = i + 1;
    }
    return call;
}

}  // namespace gravelsim
