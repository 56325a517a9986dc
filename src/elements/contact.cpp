// Contacts that only push: a tyre on the road and a bump (or rebound) stop,
// with the contact law of Modelica's Translational.Components.ElastoGap.
//
//   tyre NAME wheel road k=N/m [b=N*s/m] [n=1]
//   stop NAME upper lower gap=m k=N/m [b=N*s/m] [n=1]
//
// Each keeps its compression delta as an unknown of its own, with
//     d(delta)/dt = v(reacting) - v(pushed)
// (reacting: the road or `lower`; pushed: the wheel or `upper`), so delta is
// delta0 + x(reacting) - x(pushed). A tyre's delta0 is its static compression,
// which the DC operating point finds (the weights given with g=); a stop's is
// -gap (it engages once the two have closed by more than the gap since t = 0).
// Force on the pushed node, upward, and its reaction on the other:
//     f_c = k delta^n for delta > 0, else 0
//     f_d = b d(delta)/dt, clipped to [-f_c, f_c]
//     F = f_c + f_d
// so the contact never pulls and its force is continuous at touch-down.
// Touch-down and lift-off (delta = 0) and the ends of the clipping
// (f_d = +-f_c) are state events: the transient locates (and counts) them;
// the force is continuous across each, so the integration steps on.
#include <cmath>

#include <fmt/format.h>

#include "builders.hpp"

namespace gravelsim::elements {
namespace {

// At the operating point a tyre out of contact (delta <= 0) has no force and
// no slope, which leaves delta undetermined; this much of k per metre of
// delta (ngspice's GMIN in spirit) keeps the Newton iteration regular and
// moves the static compression by 1e-12 of itself.
constexpr double operating_point_stiffness = 1e-12;

// Where Newton starts a tyre's static compression: within a few times of
// any car's (1-5 cm), and in contact, where the law has a slope.
constexpr double compression_guess = 0.01;

struct ContactLaw {
    double k, b, n;

    struct Value {
        double force;      // F
        double d_delta;    // dF/d(delta)
        double d_rate;     // dF/d(d delta/dt)
    };

    [[nodiscard]] Value at(double delta, double rate) const {
        if (!(delta > 0.0)) return {0.0, 0.0, 0.0};
        const double fc = n == 1.0 ? k * delta : k * std::pow(delta, n);
        const double dfc = n == 1.0 ? k : k * n * std::pow(delta, n - 1.0);
        const double fd = b * rate;
        if (fd > fc) return {2.0 * fc, 2.0 * dfc, 0.0};
        if (fd < -fc) return {0.0, 0.0, 0.0};
        return {fc + fd, dfc, b};
    }
};

class Contact final : public Element, private NonlinearLoad {
public:
    // A stop starts at delta = -gap; a tyre (gap unset) where the operating point puts it.
    Contact(std::string name, SourceLoc loc, const char* kind, Unknown pushed, Unknown reacting, Unknown delta,
            ContactLaw law, std::optional<double> gap)
        : Element(std::move(name), loc), kind_(kind), pushed_(pushed), reacting_(reacting), delta_(delta),
          law_(law), gap_(gap) {}

    const char* kind() const override { return kind_; }

    // The compression's own row: v(reacting) - v(pushed) - d(delta)/dt = 0.
    void stamp(Stamper& s) const override {
        s.add_g(delta_, reacting_, 1.0);
        s.add_g(delta_, pushed_, -1.0);
        s.add_c(delta_, delta_, -1.0);
    }
    const NonlinearLoad* nonlinear() const override { return this; }

    void describe_topology(TopologyGraph& g) const override {
        // A tyre holds its two ends together at DC (its compression is
        // what the weight decides), as a spring does; a stop at rest is open.
        if (!gap_) g.inductive(reacting_, pushed_, *this);
        g.touches(pushed_, *this);
        g.touches(reacting_, *this);
        // A tyre is written wheel first (the node it pushes), a stop upper first (the node it pushes).
        g.mechanical(
            mechanical_part(gap_ ? MechanicalPart::Kind::stop : MechanicalPart::Kind::tyre, pushed_, reacting_, law_.k),
            *this);
    }

    // Under UIC a stop starts open by its gap (its row's C is -1 on delta);
    // a tyre starts just touching (delta = 0), as the law asks.
    void add_initial_charge(std::span<const double> x0, std::span<double> charge) const override {
        if (!gap_) return;
        charge[static_cast<std::size_t>(delta_)] -= -*gap_ - x0[static_cast<std::size_t>(delta_)];
    }

    // i(NAME): the contact force, pushing the pushed node (positive in contact).
    std::optional<double> current(const SolutionView& s, const SourceContext&) const override {
        return law_.at(s.value(delta_), s.value(reacting_) - s.value(pushed_)).force;
    }
    std::pair<Unknown, Unknown> terminals() const override { return {reacting_, pushed_}; }

private:
    static double value(std::span<const double> x, Unknown u) {
        return u == ground ? 0.0 : x[static_cast<std::size_t>(u)];
    }

    void jacobian_pattern(std::vector<std::pair<Unknown, Unknown>>& out) const override {
        for (Unknown row : {reacting_, pushed_}) {
            out.emplace_back(row, delta_);
            out.emplace_back(row, reacting_);
            out.emplace_back(row, pushed_);
        }
        // A stop's row at the operating point is delta = -gap instead.
        if (gap_) {
            out.emplace_back(delta_, delta_);
            out.emplace_back(delta_, reacting_);
            out.emplace_back(delta_, pushed_);
        }
    }

    void load(const LoadPoint& at, LoadOutput& out) const override {
        const double delta = value(at.x, delta_);
        const double rate = value(at.x, reacting_) - value(at.x, pushed_);
        ContactLaw::Value f = law_.at(delta, rate);
        if (at.operating_point && !gap_) {
            f.force += operating_point_stiffness * law_.k * delta;
            f.d_delta += operating_point_stiffness * law_.k;
        }
        // A current F from the reacting node through the contact into the pushed one.
        out.add_f(reacting_, f.force);
        out.add_f(pushed_, -f.force);
        const bool stop_at_rest = gap_ && at.operating_point;
        if (stop_at_rest) out.add_f(delta_, delta + *gap_ - rate);
        if (!out.wants_jacobian()) return;
        const double entries[3] = {f.d_delta, f.d_rate, -f.d_rate};
        for (std::size_t j = 0; j < 3; ++j) {
            out.set_jacobian(j, entries[j]);
            out.set_jacobian(3 + j, -entries[j]);
        }
        if (gap_) {
            out.set_jacobian(6, stop_at_rest ? 1.0 : 0.0);
            out.set_jacobian(7, stop_at_rest ? -1.0 : 0.0);
            out.set_jacobian(8, stop_at_rest ? 1.0 : 0.0);
        }
    }

    // Touch-down and lift-off, and where the damping force meets the clip.
    std::size_t root_count() const override { return law_.b > 0.0 ? 3 : 1; }
    // The force only bends at its roots: at touch-down and lift-off f_c = 0
    // clips the damping to 0, and at the clip's ends f_d = +-f_c on both sides.
    bool may_jump_at_roots() const override { return false; }
    void roots(const LoadPoint& at, std::span<double> g) const override {
        const double delta = value(at.x, delta_);
        g[0] = delta;
        if (law_.b <= 0.0) return;
        const double rate = value(at.x, reacting_) - value(at.x, pushed_);
        const double fc = delta > 0.0 ? law_.k * std::pow(delta, law_.n) : 0.0;
        g[1] = fc - law_.b * rate;
        g[2] = fc + law_.b * rate;
    }

    // Without damping the one root is delta itself; with it, the clip's
    // roots read the terminals' velocities too.
    std::optional<std::vector<Unknown>> root_reads() const override {
        if (law_.b <= 0.0) return std::vector<Unknown>{delta_};
        return std::vector<Unknown>{delta_, reacting_, pushed_};
    }

    void initial_guess(std::span<double> x) const override {
        if (!gap_) x[static_cast<std::size_t>(delta_)] = compression_guess;
    }

    const char* kind_;
    Unknown pushed_, reacting_, delta_;
    ContactLaw law_;
    std::optional<double> gap_;
};

// Where a complaint about option `key` points: its value.
SourceLoc value_loc(CardReader& reader, std::string_view key) {
    const netlist::Item* item = reader.find_option(key);
    return item != nullptr ? item->value.loc : reader.loc();
}

std::optional<ContactLaw> read_law(CardReader& reader, std::string_view usage) {
    if (reader.find_option("k") == nullptr) {
        reader.error(reader.loc(), fmt::format("{}: missing k= ({})", reader.name(), usage));
        (void)reader.option_si("b", "N*s/m|Ns/m");
        (void)reader.option_si("n", "");
        return std::nullopt;
    }
    auto k = reader.option_si("k", "N/m");
    auto b = reader.option_si("b", "N*s/m|Ns/m");
    auto n = reader.option_si("n", "");
    if (!k) return std::nullopt;
    bool ok = true;
    if (!(*k > 0.0) || !std::isfinite(*k)) {
        reader.value_error(value_loc(reader, "k"), "k",
                           fmt::format("{}: stiffness k must be positive, got {}", reader.name(), *k));
        ok = false;
    }
    if (b && (!(*b >= 0.0) || !std::isfinite(*b))) {
        reader.value_error(value_loc(reader, "b"), "b",
                           fmt::format("{}: damping b must not be negative, got {}", reader.name(), *b));
        ok = false;
    }
    if (n && (!(*n >= 1.0) || !std::isfinite(*n))) {
        reader.value_error(value_loc(reader, "n"), "n",
                           fmt::format("{}: the contact exponent n must be at least 1 (ElastoGap), got {}",
                                       reader.name(), *n));
        ok = false;
    }
    if (!ok) return std::nullopt;
    return ContactLaw{*k, b.value_or(0.0), n.value_or(1.0)};
}

}  // namespace

std::unique_ptr<Element> build_tyre(CardReader& reader) {
    auto wheel = reader.next_node("wheel node");
    auto road = reader.next_node("road node");
    auto law = read_law(reader, "tyre NAME wheel road k=N/m [b=N*s/m] [n=1]");
    bool clean = reader.finish({"k", "b", "n"});
    if (!wheel || !road || !law || !clean) return nullptr;
    std::string name = reader.context().qualified(reader.name());
    Unknown delta = reader.context().circuit().add_branch("delta(" + name + ")");
    return std::make_unique<Contact>(std::move(name), reader.loc(), "tyre", *wheel, *road, delta, *law, std::nullopt);
}

std::unique_ptr<Element> build_stop(CardReader& reader) {
    auto upper = reader.next_node("upper node");
    auto lower = reader.next_node("lower node");
    const char* usage = "stop NAME upper lower gap=m k=N/m [b=N*s/m] [n=1]";
    std::optional<double> gap;
    if (reader.find_option("gap") == nullptr) {
        reader.error(reader.loc(), fmt::format("{}: missing gap= ({})", reader.name(), usage));
    } else {
        gap = reader.option_si("gap", "m");
        if (gap && (!(*gap >= 0.0) || !std::isfinite(*gap))) {
            reader.value_error(value_loc(reader, "gap"), "gap",
                               fmt::format("{}: the gap must not be negative, got {}", reader.name(), *gap));
            gap.reset();
        }
    }
    auto law = read_law(reader, usage);
    bool clean = reader.finish({"gap", "k", "b", "n"});
    if (!upper || !lower || !gap || !law || !clean) return nullptr;
    std::string name = reader.context().qualified(reader.name());
    Unknown delta = reader.context().circuit().add_branch("delta(" + name + ")");
    return std::make_unique<Contact>(std::move(name), reader.loc(), "stop", *upper, *lower, delta, *law, gap);
}

}  // namespace gravelsim::elements
