// D: the junction diode of ngspice (level 1):
//   Dname n+ n- MODEL [area] [OFF] [AREA=a] [M=m] [TEMP=t] [DTEMP=dt]
//   .model MODEL D(IS N RS CJO VJ M TT FC BV IBV NBV IKF IKR ISR NR EG XTI TNOM)
// Current from n+ (anode) through the diode to n- (cathode); with RS > 0 the
// junction sits behind an internal node, `n+ -- RS/(area m) -- a' -- junction -- n-`.
// The laws (diode_law.cpp) and their temperature (diode_temperature.cpp)
// are ngspice 39's; this file reads the card and scatters the laws' values.
// GMIN conducts in parallel with the junction in every region, unscaled.
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "builders.hpp"
#include "diode_law.hpp"
#include "junction.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim::elements {
namespace {

class Diode final : public Element, private NonlinearLoad {
public:
    Diode(std::string name, SourceLoc loc, Unknown anode, Unknown cathode, Unknown junction, DiodeJunction j)
        : Element(std::move(name), loc), anode_(anode), cathode_(cathode), junction_(junction), j_(j) {}

    const char* kind() const override { return "diode"; }

    void stamp(Stamper& s) const override {
        if (junction_ != anode_) s.conductance(anode_, junction_, 1.0 / j_.rs);
    }
    const NonlinearLoad* nonlinear() const override { return this; }

    void describe_topology(TopologyGraph& g) const override {
        // GMIN conducts in every region.
        g.dc_path(anode_, junction_, *this);
        g.dc_path(junction_, cathode_, *this);
    }

    std::optional<double> current(const SolutionView& s, const SourceContext&) const override {
        const double vd = s.value(junction_) - s.value(cathode_);
        const Curve i = junction_current(j_, vd);
        double charge_current = 0.0;
        if (!s.xdot.empty() && has_charge())
            charge_current = junction_capacitance(j_, vd, i).value * (s.rate(junction_) - s.rate(cathode_));
        return i.value + j_.gmin * vd + charge_current;
    }
    bool current_needs_rates() const override { return has_charge(); }
    std::pair<Unknown, Unknown> terminals() const override { return {anode_, cathode_}; }

private:
    bool has_charge() const { return j_.cjo > 0 || j_.tt > 0; }

    // The four entries of a two-terminal load between junction_ and cathode_,
    // in jacobian_pattern's order.
    enum Entry : std::size_t { junction_junction, junction_cathode, cathode_junction, cathode_cathode };

    // F rows: the junction current leaves `junction_` and enters `cathode_`.
    void jacobian_pattern(std::vector<std::pair<Unknown, Unknown>>& out) const override {
        out.emplace_back(junction_, junction_);
        out.emplace_back(junction_, cathode_);
        out.emplace_back(cathode_, junction_);
        out.emplace_back(cathode_, cathode_);
    }
    void charge_pattern(std::vector<std::pair<Unknown, Unknown>>& out) const override {
        if (!has_charge()) return;
        jacobian_pattern(out);
    }

    void load(const LoadPoint& at, LoadOutput& out) const override {
        auto v = [&](Unknown u) { return u == ground ? 0.0 : at.x[static_cast<std::size_t>(u)]; };
        const double vd = v(junction_) - v(cathode_);
        const Curve i = junction_current(j_, vd);
        const double id = i.value + j_.gmin * vd;
        out.add_f(junction_, id);
        out.add_f(cathode_, -id);
        const bool charged = has_charge() && (out.wants_jacobian() || out.wants_charges());
        const Capacitance c = charged ? junction_capacitance(j_, vd, i) : Capacitance{};
        if (out.wants_jacobian()) {
            double g = i.slope + j_.gmin;
            if (has_charge() && !at.xdot.empty()) {
                // d/dvd of C(vd) vd': the charge current's dependence on vd itself.
                auto rate = [&](Unknown u) { return u == ground ? 0.0 : at.xdot[static_cast<std::size_t>(u)]; };
                g += c.slope * (rate(junction_) - rate(cathode_));
            }
            scatter(g, [&](Entry k, double value) { out.set_jacobian(k, value); });
        }
        if (out.wants_charges() && has_charge())
            scatter(c.value, [&](Entry k, double value) { out.set_charge_jacobian(k, value); });
    }

    template <typename Set>
    static void scatter(double g, Set set) {
        set(junction_junction, g);
        set(junction_cathode, -g);
        set(cathode_junction, -g);
        set(cathode_cathode, g);
    }

    // ngspice's junction limiting (forward and in breakdown), applied to
    // the junction's own node (or the cathode's, on ground).
    void limit_update(std::span<const double> x_old, std::span<double> x_new) const override {
        auto value = [](std::span<const double> x, Unknown u) { return u == ground ? 0.0 : x[static_cast<std::size_t>(u)]; };
        const double old_vd = value(x_old, junction_) - value(x_old, cathode_);
        const double new_vd = value(x_new, junction_) - value(x_new, cathode_);
        const double limited = limit_junction(new_vd, old_vd, j_.vte, j_.critical, j_.knee, j_.vtb);
        if (limited == new_vd) return;
        const double shift = limited - new_vd;
        if (junction_ != ground) {
            x_new[static_cast<std::size_t>(junction_)] += shift;
        } else if (cathode_ != ground) {
            x_new[static_cast<std::size_t>(cathode_)] -= shift;
        }
    }

    Unknown anode_, cathode_, junction_;
    DiodeJunction j_;
};

// The model card's values; a knee given as 0 is ngspice's "effect disabled".
DiodeModelCard read_card(const DeviceModel& model, double nominal_celsius) {
    auto knee = [&](const char* name) {
        const double k = model.get(name);
        return k > 0 ? k : std::numeric_limits<double>::infinity();
    };
    return DiodeModelCard{
        .is = model.get("IS"),
        .n = model.get("N"),
        .rs = model.get("RS"),
        .cjo = model.get("CJO"),
        .vj = model.get("VJ"),
        .m = model.get("M"),
        .tt = model.get("TT"),
        .fc = model.get("FC"),
        .bv = model.get("BV"),
        .ibv = model.get("IBV"),
        .nbv = model.was_given("NBV") ? model.get("NBV") : model.get("N"),
        .ikf = knee("IKF"),
        .ikr = knee("IKR"),
        .isr = model.get("ISR"),
        .nr = model.get("NR"),
        .eg = model.get("EG"),
        .xti = model.get("XTI"),
        .tnom_celsius = model.was_given("TNOM") ? model.get("TNOM") : nominal_celsius,
    };
}

bool positive_option(CardReader& reader, const char* key, std::optional<double> value) {
    if (!value || *value > 0) return true;
    reader.error(reader.loc(), fmt::format("{}: {} must be positive, got {:g}", reader.name(), key, *value));
    return false;
}

}  // namespace

std::unique_ptr<Element> build_diode(CardReader& reader) {
    auto anode = reader.next_node("anode");
    auto cathode = reader.next_node("cathode");
    const netlist::Value* model_name = reader.next_value("model name");
    std::optional<double> area;
    if (const netlist::Item* next = reader.peek();
        next != nullptr && next->kind == netlist::Item::Kind::value && !iequals(next->value.text, "off"))
        area = reader.next_number("area");
    if (auto given = reader.option("area")) area = given;
    const std::optional<double> multiplier = reader.option("m");
    const std::optional<double> temperature = reader.option("temp");
    const std::optional<double> offset = reader.option("dtemp");
    const bool off = reader.accept_keyword("off");
    bool clean = reader.finish({"area", "m", "temp", "dtemp"});
    if (!anode || !cathode || !model_name || !clean) return nullptr;
    DeviceModelPtr model = reader.context().model(*model_name, "d", "diode");
    if (!model) return nullptr;
    if (!positive_option(reader, "area", area) || !positive_option(reader, "M", multiplier)) return nullptr;
    if (off) {
        reader.context().diags().warning(reader.loc(), fmt::format("{}: OFF (a starting guess for ngspice's "
                                                                   "operating point) is ignored",
                                                                   reader.name()));
    }
    BuildContext& ctx = reader.context();
    const DiodeInstance instance{
        .area = area.value_or(1.0),
        .multiplier = multiplier.value_or(1.0),
        .temperature_celsius = temperature ? *temperature : ctx.circuit_temperature() + offset.value_or(0.0),
    };
    const auto& options = ctx.circuit().analysis.options;
    const DiodeJunction j =
        diode_junction(read_card(*model, ctx.nominal_temperature()), instance, options.gmin, options.reltol);
    std::string name = ctx.qualified(reader.name());
    Unknown junction = *anode;
    if (j.rs > 0) junction = ctx.circuit().node(name + "#internal");
    return std::make_unique<Diode>(std::move(name), reader.loc(), *anode, *cathode, junction, j);
}

}  // namespace gravelsim::elements
