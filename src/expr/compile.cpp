#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include <fmt/format.h>

#include "builtins.hpp"
#include "gravelsim/expr/expr.hpp"
#include "gravelsim/util/suggest.hpp"
#include "interpreter.hpp"

namespace gravelsim::expr {

namespace {

using Op = Program::Op;
using Code = Op::Code;

std::optional<Code> binary_code(std::string_view op) {
    constexpr std::pair<std::string_view, Code> kCodes[] = {
        {"+", Code::add}, {"-", Code::sub},  {"*", Code::mul}, {"/", Code::div},  {"^", Code::pow},
        {"**", Code::pow}, {"<", Code::lt},  {"<=", Code::le}, {">", Code::gt},   {">=", Code::ge},
        {"==", Code::eq}, {"!=", Code::ne}, {"&&", Code::and_}, {"||", Code::or_},
    };
    for (const auto& [text, code] : kCodes) {
        if (text == op) return code;
    }
    return std::nullopt;
}

// The function name at the start of a call, for pointing at just the name.
SourceLoc name_loc(const Node& call) {
    SourceLoc loc = call.loc;
    loc.length = std::max<std::uint32_t>(1, static_cast<std::uint32_t>(call.text.size()));
    return loc;
}

class Compiler {
public:
    Compiler(Binder& binder, Diagnostics& diags) : binder_(binder), diags_(diags) {}

    // Appends the program for `node`; false after reporting a problem. Keeps
    // going past a bad operand so one pass reports every unknown name.
    bool emit(const Node& node);

    std::vector<Op> take_ops() { return std::move(ops_); }

private:
    bool emit_identifier(const Node& node);
    bool emit_unary(const Node& node);
    bool emit_binary(const Node& node);
    bool emit_ternary(const Node& node);
    bool emit_call(const Node& node);
    bool emit_children(const Node& node);
    bool emit_pwl(const Node& node);
    bool malformed(const Node& node, std::string_view what);

    void push(Code code, double value = 0, std::size_t index = 0) { ops_.push_back(Op{code, value, index}); }
    void fold_from(std::size_t start);

    bool emit_user_call(const Node& node, const UserFunction& f);

    Binder& binder_;
    Diagnostics& diags_;
    std::vector<Op> ops_;
    // The user functions being expanded, innermost last: their parameters'
    // argument nodes, which are emitted in the caller's frame.
    struct Frame {
        const UserFunction* function;
        std::vector<const Node*> arguments;
    };
    std::vector<Frame> frames_;
    static constexpr std::size_t max_expansion_depth = 64;
};

bool Compiler::emit(const Node& node) {
    switch (node.kind) {
        case Node::Kind::number: push(Code::constant, node.number); return true;
        case Node::Kind::identifier: return emit_identifier(node);
        case Node::Kind::unary: return emit_unary(node);
        case Node::Kind::binary: return emit_binary(node);
        case Node::Kind::ternary: return emit_ternary(node);
        case Node::Kind::call: return emit_call(node);
    }
    return malformed(node, "node");
}

bool Compiler::malformed(const Node& node, std::string_view what) {
    // Only reachable with trees built by hand rather than by parse().
    diags_.error(node.loc, fmt::format("malformed expression {} '{}'", what, node.text));
    return false;
}

bool Compiler::emit_children(const Node& node) {
    bool ok = true;
    for (const auto& child : node.children) {
        if (!child) return malformed(node, "operand of");
        ok = emit(*child) && ok;
    }
    return ok;
}

// Operands that all folded to one constant each make the operator just
// appended constant too; running it through the interpreter keeps folded and
// run-time results identical.
void Compiler::fold_from(std::size_t start) {
    for (std::size_t i = start; i + 1 < ops_.size(); ++i) {
        if (ops_[i].code != Code::constant) return;
    }
    std::span<const Op> tail(ops_.data() + start, ops_.size() - start);
    std::vector<double> stack(std::max<std::size_t>(detail::required_stack(tail), 1));
    double value = detail::execute(tail, {}, stack.data());
    ops_.resize(start);
    push(Code::constant, value);
}

bool Compiler::emit_identifier(const Node& node) {
    if (!frames_.empty()) {
        const Frame& frame = frames_.back();
        const auto& names = frame.function->parameters;
        for (std::size_t k = 0; k < names.size(); ++k) {
            if (!iequals(names[k], node.text)) continue;
            // The argument belongs to the caller: emit it there.
            Frame inner = std::move(frames_.back());
            frames_.pop_back();
            const bool ok = emit(*inner.arguments[k]);
            frames_.push_back(std::move(inner));
            return ok;
        }
    }
    if (auto slot = binder_.bind_variable(node.text)) {
        push(Code::probe, 0, *slot);
        return true;
    }
    if (auto value = binder_.parameter(node.text)) {
        push(Code::constant, *value);
        return true;
    }
    if (iequals(node.text, "pi")) {
        push(Code::constant, std::numbers::pi);
        return true;
    }
    std::vector<std::string> names = binder_.parameter_names();
    names.emplace_back("pi");
    diags_.error(node.loc, fmt::format("unknown parameter '{}'{}", node.text, did_you_mean(node.text, names)));
    return false;
}

bool Compiler::emit_unary(const Node& node) {
    if (node.children.size() != 1) return malformed(node, "operator");
    std::optional<Code> code;
    if (node.text == "-") code = Code::neg;
    if (node.text == "!") code = Code::not_;
    if (!code && node.text != "+") return malformed(node, "operator");
    std::size_t start = ops_.size();
    if (!emit_children(node)) return false;
    if (code) {
        push(*code);
        fold_from(start);
    }
    return true;
}

bool Compiler::emit_binary(const Node& node) {
    auto code = binary_code(node.text);
    if (!code || node.children.size() != 2) return malformed(node, "operator");
    std::size_t start = ops_.size();
    if (!emit_children(node)) return false;
    push(*code == Code::pow && binder_.spice_power() ? Code::abs_pow : *code);
    fold_from(start);
    return true;
}

bool Compiler::emit_user_call(const Node& node, const UserFunction& f) {
    if (node.children.size() != f.parameters.size()) {
        diags_.error(name_loc(node), fmt::format("function '{}' takes {} argument{}, got {}", node.text,
                                                 f.parameters.size(), f.parameters.size() == 1 ? "" : "s",
                                                 node.children.size()));
        return false;
    }
    if (frames_.size() >= max_expansion_depth) {
        diags_.error(name_loc(node), fmt::format("function '{}' expands into itself more than {} times (a .func "
                                                 "that calls itself?)",
                                                 node.text, max_expansion_depth));
        return false;
    }
    Frame frame{&f, {}};
    for (const auto& child : node.children) {
        if (!child) return malformed(node, "operand of");
        frame.arguments.push_back(child.get());
    }
    frames_.push_back(std::move(frame));
    const bool ok = emit(*f.body);
    frames_.pop_back();
    return ok;
}

bool Compiler::emit_ternary(const Node& node) {
    if (node.children.size() != 3 || !node.children[0] || !node.children[1] || !node.children[2]) {
        return malformed(node, "operator");
    }
    std::size_t condition = ops_.size();
    bool ok = emit(*node.children[0]);
    std::size_t if_true = ops_.size();
    ok = emit(*node.children[1]) && ok;
    std::size_t if_false = ops_.size();
    ok = emit(*node.children[2]) && ok;
    if (!ok) return false;
    if (if_true - condition == 1 && ops_[condition].code == Code::constant) {
        // A parameter-only condition picks its branch now, so the other branch's
        // value (perhaps sqrt of a negative) never matters and probes in it are dropped.
        bool take_true = ops_[condition].value != 0.0;
        std::vector<Op> chosen(ops_.begin() + static_cast<std::ptrdiff_t>(take_true ? if_true : if_false),
                               take_true ? ops_.begin() + static_cast<std::ptrdiff_t>(if_false) : ops_.end());
        ops_.resize(condition);
        ops_.insert(ops_.end(), chosen.begin(), chosen.end());
        return true;
    }
    push(Code::select);
    return true;
}

bool Compiler::emit_call(const Node& node) {
    if (binder_.is_probe(node.text)) {
        std::size_t errors_before = diags_.error_count();
        auto slot = binder_.bind_probe(node, diags_);
        if (!slot) {
            if (diags_.error_count() == errors_before) {
                diags_.error(node.loc, fmt::format("cannot resolve probe '{}'", node.text));
            }
            return false;
        }
        push(Code::probe, 0, *slot);
        return true;
    }
    if (const UserFunction* f = binder_.user_function(node.text)) return emit_user_call(node, *f);
    if (iequals(node.text, "pwl")) return emit_pwl(node);
    auto id = detail::find_builtin(node.text);
    if (!id) {
        std::vector<std::string> names = builtin_function_names();
        diags_.error(name_loc(node),
                     fmt::format("unknown function '{}'{}", node.text, did_you_mean(node.text, names)));
        emit_children(node);
        return false;
    }
    const detail::Builtin& builtin = detail::builtins()[*id];
    // ngspice reads max(x) and min(x) of one argument as x (its own
    // examples write max(f(...)) of a single .func call).
    const bool one_sided_extremum = node.children.size() == 1 &&
                                    (iequals(builtin.name, "max") || iequals(builtin.name, "min"));
    if (one_sided_extremum) return emit_children(node);
    if (node.children.size() != static_cast<std::size_t>(builtin.arity())) {
        diags_.error(name_loc(node), fmt::format("function '{}' takes {} argument{}, got {}", node.text,
                                                 builtin.arity(), builtin.arity() == 1 ? "" : "s",
                                                 node.children.size()));
        emit_children(node);
        return false;
    }
    std::size_t start = ops_.size();
    if (!emit_children(node)) return false;
    if (iequals(builtin.name, "pow") && binder_.spice_power()) {
        push(Code::abs_pow);
        fold_from(start);
        return true;
    }
    push(builtin.arity() == 1 ? Code::call1 : Code::call2, 0, *id);
    fold_from(start);
    return true;
}

}  // namespace

// pwl(x, x1, y1, x2, y2, ...): the points must be constants (parameters
// allowed), as ngspice asks, with strictly increasing abscissae.
bool Compiler::emit_pwl(const Node& node) {
    const std::size_t arguments = node.children.size();
    if (arguments < 5 || arguments % 2 == 0) {
        diags_.error(name_loc(node), fmt::format("function 'pwl' takes x and at least two (x, y) points, got {} "
                                                 "argument{}{}",
                                                 arguments, arguments == 1 ? "" : "s",
                                                 arguments >= 5 ? " (an x without its y)" : ""));
        emit_children(node);
        return false;
    }
    const std::size_t start = ops_.size();
    if (!node.children[0] || !emit(*node.children[0])) return false;
    const std::size_t points = (arguments - 1) / 2;
    for (std::size_t k = 0; k < 2 * points; ++k) {
        const Node* written = node.children[1 + k].get();
        if (written == nullptr) return malformed(node, "operand of");
        const std::size_t before = ops_.size();
        if (!emit(*written)) return false;
        // A constant argument folds to one constant op.
        if (ops_.size() != before + 1 || ops_.back().code != Code::constant) {
            diags_.error(written->loc, fmt::format("pwl: {} {} must be a constant (numbers and parameters)",
                                                   k % 2 == 0 ? "abscissa" : "value", k / 2 + 1));
            return false;
        }
        const double value = ops_.back().value;
        if (!std::isfinite(value)) {
            diags_.error(written->loc, "pwl: the point is not a finite number");
            return false;
        }
        if (k % 2 == 0 && k > 0 && !(value > ops_[ops_.size() - 3].value)) {
            diags_.error(written->loc, fmt::format("pwl: abscissae must increase: x{} = {:g} after x{} = {:g}",
                                                   k / 2 + 1, value, k / 2, ops_[ops_.size() - 3].value));
            return false;
        }
    }
    push(Code::pwl, 0, points);
    fold_from(start);
    return true;
}

std::optional<Program> compile(const Node& root, Binder& binder, Diagnostics& diags) {
    Compiler compiler(binder, diags);
    if (!compiler.emit(root)) return std::nullopt;
    Program program;
    program.ops_ = compiler.take_ops();
    for (const Op& op : program.ops_) {
        if (op.code != Code::probe) continue;
        program.uses_probes_ = true;
        if (std::find(program.slots_.begin(), program.slots_.end(), op.index) == program.slots_.end()) {
            program.slots_.push_back(op.index);
        }
    }
    program.max_stack_ = detail::required_stack(program.ops_);
    return program;
}

std::vector<std::string> builtin_function_names() {
    std::vector<std::string> names;
    for (const auto& builtin : detail::builtins()) names.emplace_back(builtin.name);
    return names;
}

}  // namespace gravelsim::expr
