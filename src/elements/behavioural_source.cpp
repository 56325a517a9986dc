// B: the behavioural source of ngspice,
//   Bname n+ n- I={expr}   a current from n+ through the source to n-,
//   Bname n+ n- V={expr}   v(n+) - v(n-) = expr, with its own branch current,
// and the same as E/G cards: Ename n+ n- VALUE={expr} (V), Gname ... (I),
// where expr may read v(node), v(a,b), i(element) (a branch current: V, L,
// E, H or a V-form B) and `time`. The compiled expression's exact gradient
// (expr::Program::evaluate_with_gradient) is the element's Jacobian.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "builders.hpp"
#include "gravelsim/expr/forwarding_binder.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim::elements {
namespace {

// What one probe slot of the expression reads.
struct Slot {
    // linear: i() of an element without a branch unknown whose current is
    // a linear signal (a damper, a G source, a current or force source).
    enum class Kind { voltage, branch_current, time, displacement, linear };
    Kind kind = Kind::voltage;
    // voltage: v(a) - v(b); displacement: X_a - X_b, the displacement
    // unknowns of x(); branch_current: a, once resolved
    Unknown a = ground, b = ground;
    std::string element;  // branch_current: the flattened element name
    SourceLoc loc;
    LinearSignal signal;  // linear, once resolved
};

// Binds v(), i() and `time` to slots of the element, parameters to the card's scope.
class ProbeBinder final : public expr::ForwardingBinder {
public:
    ProbeBinder(CardReader& reader, std::vector<Slot>& slots)
        : ForwardingBinder(reader.context().parameters()), reader_(reader), slots_(slots) {}

    std::vector<std::string> parameter_names() const override {
        auto names = ForwardingBinder::parameter_names();
        names.emplace_back("time");
        return names;
    }
    bool is_probe(std::string_view name) const override {
        return iequals(name, "v") || iequals(name, "i") || iequals(name, "x");
    }
    bool spice_power() const override { return true; }
    std::optional<std::size_t> bind_variable(std::string_view name) override {
        if (!iequals(name, "time")) return std::nullopt;
        return add(Slot{Slot::Kind::time, ground, ground, {}, {}, {}});
    }
    std::optional<std::size_t> bind_probe(const expr::Node& call, Diagnostics& diags) override {
        auto arg = [&](std::size_t i) {
            const auto& c = *call.children[i];
            return netlist::Value{c.raw.empty() ? c.text : c.raw, c.loc, false};
        };
        if (iequals(call.text, "v") && (call.children.size() == 1 || call.children.size() == 2)) {
            Slot s;
            s.a = reader_.context().node(arg(0));
            if (call.children.size() == 2) s.b = reader_.context().node(arg(1));
            s.loc = call.loc;
            return add(s);
        }
        if (iequals(call.text, "x") && (call.children.size() == 1 || call.children.size() == 2)) {
            Circuit& circuit = reader_.context().circuit();
            Slot s;
            s.kind = Slot::Kind::displacement;
            const Unknown a = reader_.context().node(arg(0));
            if (a != ground) s.a = displacement_unknown(circuit, a, call.loc);
            if (call.children.size() == 2) {
                const Unknown b = reader_.context().node(arg(1));
                if (b != ground) s.b = displacement_unknown(circuit, b, call.loc);
            }
            s.loc = call.loc;
            return add(s);
        }
        if (iequals(call.text, "i") && call.children.size() == 1) {
            Slot s;
            s.kind = Slot::Kind::branch_current;
            s.element = reader_.context().qualified(arg(0).text);
            s.loc = call.children[0]->loc;
            return add(s);
        }
        diags.error(call.loc, fmt::format("{}: {}() takes {}", reader_.name(), call.text,
                                          iequals(call.text, "v")   ? "one node or two, v(node) or v(a,b)"
                                          : iequals(call.text, "x") ? "one node or two, x(node) or x(a,b)"
                                                                    : "one element name, i(vsource)"));
        return std::nullopt;
    }

private:
    std::size_t add(const Slot& s) {
        // One slot per distinct quantity, so the gradient has one entry for it.
        for (std::size_t k = 0; k < slots_.size(); ++k) {
            const Slot& o = slots_[k];
            if (o.kind == s.kind && o.a == s.a && o.b == s.b && o.element == s.element) return k;
        }
        slots_.push_back(s);
        return slots_.size() - 1;
    }

    CardReader& reader_;
    std::vector<Slot>& slots_;
};

class BehaviouralSource final : public Element, private NonlinearLoad {
public:
    enum class Output { current, voltage };

    BehaviouralSource(std::string name, SourceLoc loc, Output output, Unknown a, Unknown b, Unknown branch,
                      expr::Program program, std::vector<Slot> slots, const char* kind)
        : Element(std::move(name), loc), output_(output), a_(a), b_(b), k_(branch), program_(std::move(program)),
          slots_(std::move(slots)), switching_count_(program_.switching_count()),
          relating_(program_.relating_sites()), kind_(kind) {
        relates_ = std::find(relating_.begin(), relating_.end(), true) != relating_.end();
        plan();
    }

    const char* kind() const override { return kind_; }

    void resolve(const Circuit& circuit, Diagnostics& diags) override {
        for (Slot& s : slots_) {
            if (s.kind != Slot::Kind::branch_current) continue;
            const Element* e = circuit.find_element(s.element);
            // Without a branch unknown, a current that is a linear signal of
            // the unknowns and sources (a damper's b (v(a) - v(b))) is read as that.
            if (e != nullptr && !e->branch()) {
                if (auto signal = e->linear_current()) {
                    s.kind = Slot::Kind::linear;
                    s.signal = std::move(*signal);
                    continue;
                }
            }
            if (e == nullptr || !e->branch()) {
                std::vector<std::string> candidates;
                for (const auto& other : circuit.elements())
                    if (other->branch() || other->linear_current()) candidates.push_back(other->name());
                diags.error(s.loc, e == nullptr
                                       ? fmt::format("{}: unknown element '{}' in i(){}", name(), s.element,
                                                     did_you_mean(s.element, candidates))
                                       : fmt::format("{}: '{}' is a {}, whose current is not an unknown or a linear "
                                                     "signal; i() in an expression reads V, L, E, H, V-form B, R, G, "
                                                     "I and the mechanical springs, dampers and sources",
                                                     name(), s.element, e->kind()));
                continue;
            }
            s.a = *e->branch();
        }
        plan();
    }

    void stamp(Stamper& s) const override {
        if (output_ == Output::voltage) s.branch_incidence(k_, a_, b_);
    }
    const NonlinearLoad* nonlinear() const override { return this; }

    void describe_topology(TopologyGraph& g) const override {
        if (output_ == Output::voltage) {
            g.dc_path(a_, b_, *this);
            g.voltage_constraint(a_, b_, *this);
        } else if (std::all_of(slots_.begin(), slots_.end(), [](const Slot& s) { return s.kind == Slot::Kind::time; })) {
            g.touches(a_, *this);  // a current source, a function of time only
            g.touches(b_, *this);
        } else {
            // A current that depends on voltages conducts, as a nonlinear
            // resistor or transconductance would: whether it determines its
            // nodes at DC depends on its values, which is Newton's to find
            // out (an undetermined node then fails to converge, by name).
            g.dc_path(a_, b_, *this);
        }
        // A current law conducts, for the DC checks, from each node it reads
        // to its output; a V form's reading ties nothing.
        for (const Slot& s : slots_) {
            if (s.kind != Slot::Kind::voltage) continue;
            for (Unknown n : {s.a, s.b})
                if (n != ground) g.reads(n, *this, s.loc, output_ == Output::voltage ? n : a_);
        }
    }

    std::optional<double> current(const SolutionView& s, const SourceContext& ctx) const override {
        if (output_ == Output::voltage) return s.value(k_);
        std::vector<double> values(slots_.size());
        fill_values(ctx.t, s.x, values);
        return program_.evaluate(values);
    }
    std::pair<Unknown, Unknown> terminals() const override { return {a_, b_}; }
    std::optional<Unknown> branch() const override {
        if (output_ == Output::voltage) return k_;
        return std::nullopt;
    }

private:
    void fill_values(double t, std::span<const double> x, std::span<double> values) const {
        auto at = [&](Unknown u) { return u == ground ? 0.0 : x[static_cast<std::size_t>(u)]; };
        for (std::size_t k = 0; k < slots_.size(); ++k) {
            const Slot& s = slots_[k];
            switch (s.kind) {
                case Slot::Kind::voltage:
                case Slot::Kind::displacement: values[k] = at(s.a) - at(s.b); break;
                case Slot::Kind::branch_current: values[k] = at(s.a); break;
                case Slot::Kind::time: values[k] = t; break;
                case Slot::Kind::linear: values[k] = linear_value(s.signal, t, x); break;
            }
        }
    }

    // The rows this element's F touches, with their sign: the I form adds
    // its current to KCL at n+ and takes it from n-; the V form's branch row
    // is v(n+) - v(n-) - expr = 0.
    std::vector<std::pair<Unknown, double>> rows() const {
        if (output_ == Output::voltage) return {{k_, -1.0}};
        return {{a_, 1.0}, {b_, -1.0}};
    }

    // The columns a slot reads, with their signs.
    static std::vector<std::pair<Unknown, double>> columns_of(const Slot& s) {
        switch (s.kind) {
            case Slot::Kind::voltage:
            case Slot::Kind::displacement: return {{s.a, 1.0}, {s.b, -1.0}};
            case Slot::Kind::branch_current: return {{s.a, 1.0}};
            case Slot::Kind::time: return {};
            case Slot::Kind::linear: return s.signal.terms;
        }
        return {};
    }

    static double linear_value(const LinearSignal& signal, double t, std::span<const double> x) {
        double v = signal.state_value(x);
        if (signal.source != nullptr) {
            SolutionView none;
            v += signal.source_gain * signal.source->current(none, SourceContext{t, nullptr, false}).value_or(0.0);
        }
        return v;
    }

    // One Jacobian entry: row sign * column sign * d expr / d slot.
    struct Entry {
        Unknown row, col;
        double factor;
        std::size_t slot;
    };

    // The entries in declaration order, laid out once the slots are
    // resolved (load() runs at every Newton iteration and allocates nothing).
    void plan() {
        entries_.clear();
        for (const auto& [row, sign] : rows()) {
            for (std::size_t j = 0; j < slots_.size(); ++j) {
                for (const auto& [col, c] : columns_of(slots_[j])) entries_.push_back({row, col, sign * c, j});
            }
        }
        time_slot_.reset();
        for (std::size_t j = 0; j < slots_.size(); ++j)
            if (slots_[j].kind == Slot::Kind::time) time_slot_ = j;
    }

    void jacobian_pattern(std::vector<std::pair<Unknown, Unknown>>& out) const override {
        for (const Entry& e : entries_) out.emplace_back(e.row, e.col);
    }

    // The expression's kinks and jumps (u(), abs, min/max, comparisons, ?:)
    // as roots: the transient stops on each and restarts there, so that no
    // step integrates across one and the result does not depend on the grid.
    //
    // Its relations (comparisons, u(), sgn(): Program::relating_sites) keep
    // a mode each (expr::site_mode): frozen on the side they had at the
    // step's start, so that no Newton iterate switches the law (where both
    // sides push the state onto the surface no step would have a solution
    // on either side); a root moves them to the side crossed into, and a
    // root that chatters makes them slide (slide()).
    std::size_t root_count() const override { return switching_count_; }
    bool may_jump_at_roots() const override { return program_.may_jump(); }
    std::size_t mode_count() const override { return relates_ ? switching_count_ : 0; }
    void roots(const LoadPoint& at, std::span<double> g) const override {
        switching_at(at, g);
        for (std::size_t k = 0; k < at.modes.size() && k < g.size(); ++k) {
            const int mode = at.modes[k];
            if (mode == expr::site_mode::live || !relating_[k]) continue;
            if (expr::site_mode::is_sliding(mode)) {
                // Where it leaves its band, on either side.
                g[k] = 0.5 * expr::site_mode::band_of(mode) - std::fabs(g[k]);
            } else {
                // Positive while the state is on the frozen side, negative
                // once it is past the surface. Never exactly 0: a restart at
                // the surface itself (g within rounding of 0) would otherwise
                // start IDAS on a zero, which it does not report leaving, and
                // a state that then left on the wrong side would never be caught.
                g[k] = mode * g[k];
                if (g[k] == 0.0) g[k] = std::numeric_limits<double>::min();
            }
        }
    }
    void cross_root_at(const LoadPoint& at, std::size_t root, int direction, std::span<int> modes) const override {
        if (root >= modes.size() || !relating_[root]) return;
        if (modes[root] == expr::site_mode::live) {
            modes[root] = direction;
            return;
        }
        if (!expr::site_mode::is_sliding(modes[root])) {
            // Past the surface: the other side (rising would be a return to the frozen side).
            if (direction < 0) modes[root] = -modes[root];
            return;
        }
        // Out of the band: on the side the switching function left it by.
        std::vector<double> g(switching_count_);
        switching_at(at, g);
        modes[root] = g[root] > 0 ? 1 : (g[root] < 0 ? -1 : expr::site_mode::live);
    }
    // Its other sites are evaluated live, and restart the run where they
    // cross as they did before relations had modes.
    bool restarts_at(std::size_t root) const override {
        return root < relating_.size() && !relating_[root] && program_.may_jump();
    }
    // The live relations frozen on the side their switching function is
    // on (one at exactly 0 stays live); frozen and sliding ones are kept,
    // since only their roots change them.
    bool settle_modes(const LoadPoint& at, std::span<int> modes) const override {
        std::vector<double> g(switching_count_);
        switching_at(at, g);
        bool changed = false;
        for (std::size_t k = 0; k < modes.size(); ++k) {
            if (!relating_[k] || modes[k] != expr::site_mode::live || g[k] == 0.0) continue;
            modes[k] = g[k] > 0 ? 1 : -1;
            changed = true;
        }
        return changed;
    }
    // At a restart, also a frozen relation the state is past (its
    // argument jumped with a source corner or another element's event) is
    // moved to the side the state is on: its root function would start
    // negative there, and IDAS would never see it cross.
    bool hold_relations(const LoadPoint& at, std::span<int> modes) const override {
        bool changed = settle_modes(at, modes);
        std::vector<double> g(switching_count_);
        switching_at(at, g);
        for (std::size_t k = 0; k < modes.size(); ++k) {
            const int mode = modes[k];
            if (!relating_[k] || mode == expr::site_mode::live || expr::site_mode::is_sliding(mode)) continue;
            if (mode * g[k] < 0.0) {
                modes[k] = -mode;
                changed = true;
            }
        }
        return changed;
    }
    // The band: kBandTolerances times how far the switching function moves
    // when each probe moves by its tolerance scale (kProbeTolerance, the
    // default vntol's 1 uV, relative above unit size), so the ramp is
    // narrow against the integrator's accuracy and still has a slope the
    // corrector can follow. This measures a scale, not a Jacobian entry.
    bool slide(std::size_t root, const LoadPoint& at, std::span<int> modes) const override {
        if (root >= modes.size() || !relating_[root] || expr::site_mode::is_sliding(modes[root])) return false;
        std::vector<double> values(slots_.size()), g(switching_count_), moved(switching_count_);
        fill_values(at.t, at.x, values);
        program_.switching(values, g);
        double scale = 0.0;
        for (std::size_t k = 0; k < values.size(); ++k) {
            if (slots_[k].kind == Slot::Kind::time) continue;
            const double p = values[k];
            const double step = kProbeTolerance * std::max(1.0, std::fabs(p));
            values[k] = p + step;
            program_.switching(values, moved);
            double up = moved[root];
            values[k] = p - step;
            program_.switching(values, moved);
            scale += 0.5 * std::fabs(up - moved[root]);
            values[k] = p;
        }
        const double band = kBandTolerances * scale;
        if (!(band > 0.0) || !std::isfinite(band)) return false;
        modes[root] = expr::site_mode::sliding(band);
        return true;
    }
    static constexpr double kProbeTolerance = 1e-6;
    static constexpr double kBandTolerances = 100.0;

    void switching_at(const LoadPoint& at, std::span<double> g) const {
        constexpr std::size_t kInline = 16;
        std::array<double, kInline> inline_values;
        std::vector<double> heap;
        std::span<double> values(inline_values.data(), std::min(slots_.size(), kInline));
        if (slots_.size() > kInline) {
            heap.resize(slots_.size());
            values = heap;
        }
        fill_values(at.t, at.x, values);
        program_.switching(values, g);
    }

    void load(const LoadPoint& at, LoadOutput& out) const override {
        constexpr std::size_t kInline = 16;
        std::array<double, 2 * kInline> inline_storage;  // filled below; not zeroed on this hot path
        std::vector<double> heap;
        double* storage = inline_storage.data();
        if (slots_.size() > kInline) {
            heap.resize(2 * slots_.size());
            storage = heap.data();
        }
        std::span<double> values(storage, slots_.size());
        std::span<double> gradient(storage + slots_.size(), slots_.size());
        fill_values(at.t, at.x, values);
        const std::span<const int> modes = relates_ ? at.modes : std::span<const int>{};
        if (!out.wants_jacobian()) {
            const double f = program_.evaluate(values, modes);
            if (output_ == Output::voltage) {
                out.add_f(k_, -f);
            } else {
                out.add_f(a_, f);
                out.add_f(b_, -f);
            }
            return;
        }
        const double f = program_.evaluate_with_gradient(values, gradient, modes);
        if (output_ == Output::voltage) {
            out.add_f(k_, -f);
            if (time_slot_) out.add_f_rate(k_, -gradient[*time_slot_]);
        } else {
            out.add_f(a_, f);
            out.add_f(b_, -f);
            if (time_slot_) {
                out.add_f_rate(a_, gradient[*time_slot_]);
                out.add_f_rate(b_, -gradient[*time_slot_]);
            }
        }
        for (std::size_t k = 0; k < entries_.size(); ++k)
            out.set_jacobian(k, entries_[k].factor * gradient[entries_[k].slot]);
    }

    // One law on other unknowns: the same program, the same kinds of probe
    // in the same slots, the same output form.
    bool reads_time() const override { return time_slot_.has_value(); }

    std::string batch_signature() const override {
        // A linear slot reads a varying number of unknowns: such sources load one by one.
        if (std::any_of(slots_.begin(), slots_.end(), [](const Slot& s) { return s.kind == Slot::Kind::linear; }))
            return {};
        // A batch evaluates live; relations with modes load one by one.
        if (relates_) return {};
        std::string signature = output_ == Output::voltage ? "bv" : "bi";
        for (const Slot& s : slots_) signature.push_back(static_cast<char>('0' + static_cast<int>(s.kind)));
        signature.push_back(':');
        return signature + program_.signature();
    }

    std::unique_ptr<LoadBatch> make_batch(std::span<const NonlinearLoad* const> members) const override;

    Output output_;
    Unknown a_, b_, k_;
    expr::Program program_;
    std::vector<Slot> slots_;
    std::vector<Entry> entries_;
    std::optional<std::size_t> time_slot_;
    std::size_t switching_count_ = 0;
    std::vector<bool> relating_;  // per switching site: a relation with a mode
    bool relates_ = false;
    const char* kind_;
};

// The F of many B sources of one law (NonlinearLoad::make_batch): the
// unknowns each probe reads and the rows each result goes to, laid out once,
// then one pass of the program over all of them.
class BehaviouralBatch final : public LoadBatch {
public:
    BehaviouralBatch(const expr::Program& program, std::size_t slots, std::size_t count)
        : program_(program), slots_(slots), count_(count), plus_(slots * count), minus_(slots * count),
          rows_(2 * count), time_(slots, false),
          scratch_((slots + program.stack_size() + 1) * count) {}

    void add_f(double t, std::span<const double> x, std::span<double> f) override {
        double* values = scratch_.data();
        double* stack = values + slots_ * count_;
        double* results = stack + program_.stack_size() * count_;
        auto at = [&](Unknown u) { return u == ground ? 0.0 : x[static_cast<std::size_t>(u)]; };
        for (std::size_t k = 0; k < slots_; ++k) {
            double* column = values + k * count_;
            const Unknown* plus = plus_.data() + k * count_;
            const Unknown* minus = minus_.data() + k * count_;
            if (time_[k]) {
                for (std::size_t m = 0; m < count_; ++m) column[m] = t;
            } else {
                for (std::size_t m = 0; m < count_; ++m) column[m] = at(plus[m]) - at(minus[m]);
            }
        }
        program_.evaluate_batch({values, slots_ * count_}, count_, {stack, program_.stack_size() * count_},
                                {results, count_});
        for (std::size_t m = 0; m < count_; ++m) {
            const Unknown into = rows_[2 * m], from = rows_[2 * m + 1];
            if (into != ground) f[static_cast<std::size_t>(into)] += results[m];
            if (from != ground) f[static_cast<std::size_t>(from)] -= results[m];
        }
    }

    // Probe k of member m reads v(plus) - v(minus) (a branch current: plus, minus ground), or the time.
    void set_probe(std::size_t k, std::size_t m, Unknown plus, Unknown minus, bool time) {
        plus_[k * count_ + m] = plus;
        minus_[k * count_ + m] = minus;
        time_[k] = time;
    }
    // Member m's result is added to row `into` and taken from row `from`.
    void set_rows(std::size_t m, Unknown into, Unknown from) {
        rows_[2 * m] = into;
        rows_[2 * m + 1] = from;
    }

private:
    const expr::Program& program_;
    std::size_t slots_, count_;
    std::vector<Unknown> plus_, minus_, rows_;
    std::vector<bool> time_;
    std::vector<double> scratch_;
};

std::unique_ptr<LoadBatch> BehaviouralSource::make_batch(std::span<const NonlinearLoad* const> members) const {
    auto batch = std::make_unique<BehaviouralBatch>(program_, slots_.size(), members.size());
    for (std::size_t m = 0; m < members.size(); ++m) {
        // One signature: every member is a BehaviouralSource with these slot kinds and this form.
        const auto& member = static_cast<const BehaviouralSource&>(*members[m]);
        for (std::size_t k = 0; k < slots_.size(); ++k) {
            const Slot& s = member.slots_[k];
            switch (s.kind) {
                case Slot::Kind::voltage:
                case Slot::Kind::displacement: batch->set_probe(k, m, s.a, s.b, false); break;
                case Slot::Kind::branch_current: batch->set_probe(k, m, s.a, ground, false); break;
                case Slot::Kind::time: batch->set_probe(k, m, ground, ground, true); break;
                case Slot::Kind::linear: break;  // never batched (batch_signature)
            }
        }
        // The V form's branch row is v(n+) - v(n-) - expr: the result is taken from it.
        if (output_ == Output::voltage) batch->set_rows(m, ground, member.k_);
        else batch->set_rows(m, member.a_, member.b_);
    }
    return batch;
}

}  // namespace

namespace {

std::unique_ptr<Element> make_tree_source(CardReader& reader, Unknown a, Unknown b, const expr::Node& tree,
                                          BehaviouralSource::Output output, const char* kind) {
    std::vector<Slot> slots;
    ProbeBinder binder(reader, slots);
    auto program = expr::compile(tree, binder, reader.context().diags());
    if (!program) return nullptr;
    std::string name = reader.context().qualified(reader.name());
    Unknown branch = ground;
    if (output == BehaviouralSource::Output::voltage) branch = reader.context().circuit().add_branch("i(" + name + ")");
    return std::make_unique<BehaviouralSource>(std::move(name), reader.loc(), output, a, b, branch,
                                               std::move(*program), std::move(slots), kind);
}

std::unique_ptr<Element> make_expression_source(CardReader& reader, Unknown a, Unknown b, const netlist::Value& text,
                                                BehaviouralSource::Output output, const char* kind,
                                                double multiplier = 1.0) {
    expr::NodePtr tree = expr::parse(text.text, text.loc, reader.context().diags());
    if (!tree) return nullptr;
    if (multiplier != 1.0) {
        // ngspice's m= on a G source: that many in parallel, the expression times m.
        auto m = std::make_shared<expr::Node>(expr::Node{expr::Node::Kind::number, text.loc, multiplier, "", "", {}});
        tree = std::make_shared<expr::Node>(expr::Node{expr::Node::Kind::binary, text.loc, 0, "*", "", {tree, m}});
    }
    return make_tree_source(reader, a, b, *tree, output, kind);
}

}  // namespace

std::unique_ptr<Element> make_law_source(CardReader& reader, Unknown a, Unknown b, const expr::Node& law,
                                         bool voltage, const char* kind) {
    return make_tree_source(reader, a, b, law,
                            voltage ? BehaviouralSource::Output::voltage : BehaviouralSource::Output::current, kind);
}

std::unique_ptr<Element> build_behavioural_source(CardReader& reader) {
    auto a = reader.next_node("positive node");
    auto b = reader.next_node("negative node");
    const netlist::Value* current = reader.option_text("i");
    const netlist::Value* voltage = reader.option_text("v");
    bool clean = reader.finish({"i", "v"});
    if (!a || !b || !clean) return nullptr;
    if ((current == nullptr) == (voltage == nullptr)) {
        reader.error(current != nullptr ? voltage->loc : reader.loc(),
                     fmt::format("{}: a B source takes exactly one of I={{expr}} and V={{expr}}", reader.name()));
        return nullptr;
    }
    if (current != nullptr)
        return make_expression_source(reader, *a, *b, *current, BehaviouralSource::Output::current, "behavioural source");
    return make_expression_source(reader, *a, *b, *voltage, BehaviouralSource::Output::voltage, "behavioural source");
}

std::unique_ptr<Element> make_behavioural_force(CardReader& reader, Unknown on, Unknown against,
                                                const netlist::Value& law) {
    // A current from `against` through the source into `on`, as the force card's.
    return make_expression_source(reader, against, on, law, BehaviouralSource::Output::current, "behavioural force");
}

// VALUE={expr} on E and G; ngspice 39 also reads G's expression as cur='expr'.
bool has_value_expression(const CardReader& reader) {
    return reader.find_option("value") != nullptr ||
           (std::tolower(static_cast<unsigned char>(reader.name()[0])) == 'g' && reader.find_option("cur") != nullptr);
}

std::unique_ptr<Element> build_value_source(CardReader& reader, bool voltage) {
    auto a = reader.next_node("positive output node");
    auto b = reader.next_node("negative output node");
    const netlist::Value* value = reader.option_text("value");
    const netlist::Value* cur = voltage ? nullptr : reader.option_text("cur");
    std::optional<double> multiplier = voltage ? std::nullopt : reader.option("m");
    bool clean = reader.finish(voltage ? std::vector<std::string>{"value"} : std::vector<std::string>{"value", "cur", "m"});
    if (!a || !b || !clean || (value == nullptr) == (cur == nullptr)) {
        if (value != nullptr && cur != nullptr)
            reader.error(cur->loc, fmt::format("{}: give either VALUE= or cur=, not both", reader.name()));
        return nullptr;
    }
    return make_expression_source(reader, *a, *b, value != nullptr ? *value : *cur,
                                  voltage ? BehaviouralSource::Output::voltage : BehaviouralSource::Output::current,
                                  voltage ? "voltage source (VALUE=)" : "current source (VALUE=)",
                                  multiplier.value_or(1.0));
}

}  // namespace gravelsim::elements
