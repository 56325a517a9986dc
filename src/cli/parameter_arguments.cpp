#include "parameter_arguments.hpp"

#include <cstdio>

namespace gravelsim {

std::optional<std::vector<api::Override>> parameter_arguments(const std::vector<std::string>& given) {
    std::vector<api::Override> out;
    for (const auto& text : given) {
        const auto eq = text.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
            std::fprintf(stderr, "gravelsim: error: --param expects NAME=VALUE, got '%s'\n", text.c_str());
            return std::nullopt;
        }
        out.push_back({text.substr(0, eq), text.substr(eq + 1)});
    }
    return out;
}

}  // namespace gravelsim
