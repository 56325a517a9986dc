// The structural cards the parser consumes itself: .subckt/.ends and .include.
#include <fmt/format.h>

#include "gravelsim/util/suggest.hpp"
#include "parser_impl.hpp"
#include "source_file.hpp"

namespace gravelsim::netlist::detail {

namespace {

std::string describe(const SubcktDef& def) {
    return def.name.empty() ? std::string("'.subckt'") : fmt::format("'.subckt {}'", def.name);
}

}  // namespace

void Parser::open_subckt(FileContext& ctx, bool lexed_ok) {
    ItemGrouper& g = ctx.grouper;
    auto def = std::make_shared<SubcktDef>();
    def->loc = g.token(0).loc;
    // A definition we cannot use is still pushed, unlinked, so its body and
    // its .ends are consumed without a cascade of follow-on errors.
    bool usable = true;
    if (open_.size() >= limits_.max_subckt_depth) {
        diags_->error(def->loc, fmt::format("'.subckt' definitions are nested deeper than {}", limits_.max_subckt_depth));
        usable = false;
    }
    std::size_t i = 1;
    if (g.size() < 2 || g.token(1).kind != TokenKind::word || g.starts_assignment(1)) {
        if (usable) diags_->error(def->loc, "'.subckt' needs a name");
        usable = false;
    } else {
        def->name = std::string(g.token(1).text);
        def->name_loc = g.token(1).loc;
        i = 2;
    }

    // HSPICE's parenthesised pin list, .subckt NAME (a b c): read as the pins.
    if (i == 2 && i < g.size() && g.token(i).kind == TokenKind::lparen && g.match(i) != ItemGrouper::npos) {
        const std::size_t close = g.match(i);
        bool pins_only = true;
        for (std::size_t k = i + 1; k < close; ++k)
            pins_only = pins_only && (g.token(k).kind == TokenKind::word || g.token(k).kind == TokenKind::comma);
        if (pins_only) {
            for (std::size_t k = i + 1; k < close; ++k)
                if (g.token(k).kind == TokenKind::word) def->pins.push_back(g.value_of(k));
            i = close + 1;
        }
    }

    bool saw_params_keyword = false;
    for (; i < g.size(); ++i) {
        const Token& t = g.token(i);
        if (t.kind == TokenKind::word && iequals(t.text, "params:")) {
            saw_params_keyword = true;
            ++i;
            break;
        }
        if (g.starts_assignment(i)) break;
        if (t.kind == TokenKind::word) {
            def->pins.push_back(g.value_of(i));
        } else {
            diags_->error(g.span_loc(i, i), fmt::format("expected a pin name of {}, found '{}'", describe(*def),
                                                       g.raw_text(i, i)));
            if (t.kind == TokenKind::lparen && g.match(i) != ItemGrouper::npos) i = g.match(i);
        }
    }

    std::vector<Item> params;
    // After a lexer error the last parameter would only be reported as missing.
    if (lexed_ok) {
        g.group(i, RhsRule::param, params);
        finish_items(params);
    }
    for (Item& item : params) {
        if (item.kind == Item::Kind::assignment) {
            def->params.push_back(std::move(item));
        } else {
            diags_->error(item.loc, fmt::format("expected 'name=value' after {} of {}",
                                               saw_params_keyword ? "'params:'" : "the pins", describe(*def)));
        }
    }

    if (usable && building()) scope().subckts.push_back(def);
    open_.push_back(std::move(def));
}

void Parser::close_subckt(FileContext& ctx) {
    ItemGrouper& g = ctx.grouper;
    if (open_.size() <= ctx.subckt_base) {
        diags_->error(g.token(0).loc, "'.ends' without a matching '.subckt'");
        return;
    }
    const SubcktDef& def = *open_.back();
    if (g.size() >= 2 && g.token(1).kind == TokenKind::word && !def.name.empty() &&
        !iequals(g.token(1).text, def.name)) {
        diags_->error(g.token(1).loc,
                     fmt::format("'.ends {}' does not match the open {}", g.token(1).text, describe(def)));
        diags_->note(def.loc, fmt::format("{} starts here", describe(def)));
    }
    open_.pop_back();
}

void Parser::report_unclosed(std::size_t base) {
    // A definition may not straddle files: the included file must close what it opens.
    for (std::size_t k = base; k < open_.size(); ++k) {
        diags_->error(open_[k]->loc, fmt::format("{} is never closed by '.ends'", describe(*open_[k])));
    }
    open_.resize(std::min(open_.size(), base));
}

void Parser::include(FileContext& ctx, bool library) {
    ItemGrouper& g = ctx.grouper;
    const char* card = library ? "'.lib'" : "'.include'";
    if (g.size() < 2 || (g.token(1).kind != TokenKind::word && g.token(1).kind != TokenKind::expression)) {
        diags_->error(g.token(0).loc, fmt::format("{} needs a file name", card));
        return;
    }
    std::string written;
    std::size_t last = 1;
    const Token& t = g.token(1);
    if (t.kind == TokenKind::word && t.text.front() == '"') {
        // A quoted name may hold spaces and so span several tokens.
        while (last < g.size()) {
            const Token& u = g.token(last);
            bool closes = u.kind == TokenKind::word && u.text.back() == '"' && (last > 1 || u.text.size() > 1);
            if (closes) break;
            ++last;
        }
        if (last == g.size() || g.token(last).first_part != t.first_part) {
            diags_->error(t.loc, "unterminated '\"' in the file name");
            return;
        }
        std::string raw = g.raw_text(1, last);
        written = raw.substr(1, raw.size() - 2);
    } else {
        written = std::string(t.text);
    }
    const SourceLoc where = g.span_loc(1, last);
    if (written.empty()) {
        diags_->error(where, fmt::format("{} needs a file name", card));
        return;
    }
    std::optional<std::string> section;
    SourceLoc section_loc;
    if (library) {
        if (last + 1 >= g.size() || g.token(last + 1).kind != TokenKind::word) {
            diags_->error(where, "'.lib FILE SECTION' needs the section's name after the file");
            return;
        }
        section = to_lower(g.token(last + 1).text);
        section_loc = g.token(last + 1).loc;
    }

    std::filesystem::path path(written);
    std::filesystem::path base = std::filesystem::path(sources_.path(ctx.file)).parent_path();
    if (path.is_relative() && !base.empty()) path = base / path;
    path = path.lexically_normal();
    std::string label = path.string();

    if (includes_.size() > limits_.max_include_depth) {
        diags_->error(where, fmt::format("'.include' files are nested deeper than {}", limits_.max_include_depth));
        return;
    }
    std::filesystem::path identity = file_identity(path);
    for (std::size_t k = 0; k < includes_.size(); ++k) {
        // A library may read another section of itself.
        if (includes_[k].identity != identity || includes_[k].section != section) continue;
        std::string chain;
        for (std::size_t m = k; m < includes_.size(); ++m) chain += includes_[m].label + " -> ";
        diags_->error(where, "include cycle: " + chain + label);
        return;
    }
    std::uint32_t file = 0;
    if (auto known = read_files_.find(identity); known != read_files_.end()) {
        file = known->second;
    } else {
        // A device or a pipe (/dev/zero, /dev/stdin) would never end, or never come.
        std::error_code status_error;
        auto type = std::filesystem::status(path, status_error).type();
        if (!status_error && type != std::filesystem::file_type::regular &&
            type != std::filesystem::file_type::directory) {
            diags_->error(where, fmt::format("cannot include '{}': not a regular file", label));
            return;
        }
        std::string text;
        if (std::error_code ec = read_whole_file(path, text)) {
            diags_->error(where, fmt::format("cannot open {} file '{}': {}", library ? "library" : "include", label,
                                             ec.message()));
            return;
        }
        // From here on the tokens of this card may dangle: adding a file can move
        // the text they view.
        file = sources_.add(label, std::move(text));
        read_files_.emplace(identity, file);
    }
    includes_.push_back({std::move(identity), std::move(label), section});
    parse_body(file, false, section, section_loc);
    includes_.pop_back();
}

}  // namespace gravelsim::netlist::detail
