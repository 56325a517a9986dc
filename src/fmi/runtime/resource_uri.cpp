#include "resource_uri.hpp"

namespace gravelsim::fmi {

std::string resource_path(const char* uri) {
    std::string s = uri != nullptr ? uri : "";
    if (s.rfind("file://", 0) == 0) {
        s = s.substr(7);
        if (s.rfind("localhost/", 0) == 0) s = s.substr(9);
    } else if (s.rfind("file:", 0) == 0) {
        s = s.substr(5);
    }
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size()) {
            out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

}  // namespace gravelsim::fmi
