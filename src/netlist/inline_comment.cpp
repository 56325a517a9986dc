#include "gravelsim/netlist/inline_comment.hpp"

namespace gravelsim::netlist {
namespace {

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string trimmed(std::string_view text) {
    while (!text.empty() && blank(text.front())) text.remove_prefix(1);
    while (!text.empty() && blank(text.back())) text.remove_suffix(1);
    return std::string(text);
}

}  // namespace

std::string inline_comment(std::string_view line) {
    int braces = 0;
    bool quoted = false, after_blank = true;
    for (std::size_t k = 0; k < line.size(); ++k) {
        const char c = line[k];
        if (quoted) {
            quoted = c != '\'';
        } else if (braces > 0) {
            braces += c == '{' ? 1 : c == '}' ? -1 : 0;
        } else if (c == ';' || (c == '$' && after_blank)) {
            return trimmed(line.substr(k + 1));
        } else if (c == '{') {
            braces = 1;
        } else if (c == '\'') {
            quoted = true;
        }
        after_blank = blank(c);
    }
    return {};
}

}  // namespace gravelsim::netlist
