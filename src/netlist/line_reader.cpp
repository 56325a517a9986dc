#include <cstring>

#include <fmt/format.h>

#include "gravelsim/netlist/lexer.hpp"

namespace gravelsim::netlist {

LineReader::LineReader(const SourceManager& sources, std::uint32_t file, std::size_t max_line_length)
    : sources_(sources), file_(file), max_line_length_(max_line_length) {}

// Reads the physical line at pos_. With `diags`, an over-long line or a NUL
// byte is reported and makes the line unusable; without, nobody will look at
// the content (the body of a .control block).
bool LineReader::scan(std::string_view text, Scanned& out, Diagnostics* diags) {
    if (pos_ >= text.size()) return false;
    const char* start = text.data() + pos_;
    std::size_t remaining = text.size() - pos_;
    const void* newline = std::memchr(start, '\n', remaining);
    std::size_t length = newline ? static_cast<std::size_t>(static_cast<const char*>(newline) - start) : remaining;
    std::size_t next = pos_ + length + (newline ? 1 : 0);
    if (length > 0 && start[length - 1] == '\r') --length;

    out = Scanned{};
    out.line = PhysicalLine{pos_, length, ++line_, 0};
    pos_ = next;

    std::size_t first = 0;
    while (first < length && is_blank(start[first])) ++first;
    out.first_char = first;
    if (diags) {
        if (length > max_line_length_) {
            diags->error(SourceLoc{file_, line_, 1, 1},
                         fmt::format("line is {} bytes long; the limit is {}", length, max_line_length_));
            out.usable = false;
        } else if (const void* nul = std::memchr(start, '\0', length)) {
            auto col = static_cast<std::uint32_t>(static_cast<const char*>(nul) - start) + 1;
            diags->error(SourceLoc{file_, line_, col, 1}, "unexpected NUL byte");
            out.usable = false;
        }
    }
    if (first == length) {
        out.kind = Kind::ignorable;
        return true;
    }
    // '$' and ';' open inline comments; at the start of a line they make it a comment line.
    char c = start[first];
    if (c == '*' || c == ';' || c == '$') {
        out.kind = Kind::ignorable;
    } else if (c == '+') {
        out.kind = Kind::continuation;
        out.line.content = static_cast<std::uint32_t>(first + 1);
    } else {
        out.kind = Kind::card;
    }
    return true;
}

bool LineReader::read_first_line(PhysicalLine& out, bool& usable, Diagnostics& diags) {
    std::string_view text = sources_.text(file_);
    Scanned scanned;
    if (!scan(text, scanned, &diags)) return false;
    out = scanned.line;
    usable = scanned.usable;
    return true;
}

bool LineReader::next(LogicalLine& out, Diagnostics& diags) {
    // Fetched anew on every call: an .include handled since the last call may
    // have moved the text.
    std::string_view text = sources_.text(file_);
    out.file = file_;
    out.file_text = text;
    out.parts.clear();
    out.unusable = false;

    Scanned scanned;
    for (;;) {
        if (pending_) {
            scanned = *pending_;
            pending_.reset();
        } else if (!scan(text, scanned, &diags)) {
            return false;
        }
        if (scanned.kind == Kind::card) break;
        if (scanned.kind == Kind::continuation) {
            diags.error(SourceLoc{file_, scanned.line.line, scanned.line.content, 1},
                        "continuation line '+' has no card to continue");
        }
    }
    out.parts.push_back(scanned.line);
    out.unusable = !scanned.usable;

    // Comment and blank lines between a card and its '+' lines do not end the
    // card (as in ngspice), so look past them.
    while (scan(text, scanned, &diags)) {
        if (scanned.kind == Kind::ignorable) continue;
        if (scanned.kind == Kind::card) {
            pending_ = scanned;
            break;
        }
        out.parts.push_back(scanned.line);
        if (!scanned.usable) out.unusable = true;
    }
    return true;
}

}  // namespace gravelsim::netlist
