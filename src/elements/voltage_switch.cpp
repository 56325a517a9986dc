// ngspice's switches, S controlled by a voltage and W by a current:
//   Sname n+ n- nc+ nc- MODEL [ON|OFF]   with   .model MODEL SW(VT VH RON ROFF)
//   Wname n+ n- VCTRL MODEL [ON|OFF]     with   .model MODEL CSW(IT IH RON ROFF)
// a resistance RON or ROFF between n+ and n-. With the control c, S's
// v(nc+) - v(nc-) or W's current through VCTRL (n+ to n- inside it), it
// turns on where c rises through VT + VH (IT + IH) and off where it falls
// through VT - VH (IT - IH), keeping its state in between (hysteresis);
// ON/OFF is the state to start with inside the band (OFF by default). The
// switching instants are state events: the transient locates each crossing
// and restarts there, so the result does not depend on the output grid.
// Both are one element: the control is the difference of two unknowns, S's
// two controlling nodes or W's controlling branch current and ground.
#include <fmt/format.h>

#include "builders.hpp"
#include "controlling_branch.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim::elements {
namespace {

class ControlledSwitch final : public Element, private NonlinearLoad {
public:
    // The threshold and hysteresis in the control's unit (V for S, A for W).
    struct Law {
        double threshold, hysteresis, ron, roff;
        bool start_on;
    };
    // S: controlled by v(c) - v(d).
    ControlledSwitch(std::string name, SourceLoc loc, Unknown a, Unknown b, Unknown c, Unknown d, Law law)
        : Element(std::move(name), loc), a_(a), b_(b), c_(c), d_(d), vt_(law.threshold), vh_(law.hysteresis),
          gon_(1.0 / law.ron), goff_(1.0 / law.roff), start_on_(law.start_on) {}
    // W: controlled by the branch current of `controller`, found by resolve().
    ControlledSwitch(std::string name, SourceLoc loc, Unknown a, Unknown b, std::string controller,
                     SourceLoc controller_loc, Law law)
        : ControlledSwitch(std::move(name), loc, a, b, ground, ground, law) {
        controller_ = std::move(controller);
        controller_loc_ = controller_loc;
    }

    const char* kind() const override { return controller_.empty() ? "switch" : "current-controlled switch"; }
    void stamp(Stamper& /*s*/) const override {}
    const NonlinearLoad* nonlinear() const override { return this; }

    void resolve(const Circuit& circuit, Diagnostics& diags) override {
        if (controller_.empty()) return;
        if (auto branch = controlling_branch(circuit, diags, name(), controller_, controller_loc_)) c_ = *branch;
    }

    void describe_topology(TopologyGraph& g) const override {
        g.dc_path(a_, b_, *this);  // ROFF conducts too
        if (!controller_.empty()) return;  // a branch current is no node to sense
        g.senses(c_, *this);
        g.senses(d_, *this);
    }

    // A switch's current needs its mode, which only the analysis holds:
    // i() of a switch is not offered (probe the voltage across it instead).
    std::optional<double> current(const SolutionView&, const SourceContext&) const override { return std::nullopt; }
    bool has_through_current() const override { return false; }
    std::pair<Unknown, Unknown> terminals() const override { return {a_, b_}; }

private:
    static double value(std::span<const double> x, Unknown u) {
        return u == ground ? 0.0 : x[static_cast<std::size_t>(u)];
    }
    double control(const LoadPoint& at) const { return value(at.x, c_) - value(at.x, d_); }
    double conductance(const LoadPoint& at) const { return at.modes[0] != 0 ? gon_ : goff_; }

    void jacobian_pattern(std::vector<std::pair<Unknown, Unknown>>& out) const override {
        out.emplace_back(a_, a_);
        out.emplace_back(a_, b_);
        out.emplace_back(b_, a_);
        out.emplace_back(b_, b_);
    }

    void load(const LoadPoint& at, LoadOutput& out) const override {
        const double g = conductance(at);
        const double i = g * (value(at.x, a_) - value(at.x, b_));
        out.add_f(a_, i);
        out.add_f(b_, -i);
        if (!out.wants_jacobian()) return;
        out.set_jacobian(0, g);
        out.set_jacobian(1, -g);
        out.set_jacobian(2, -g);
        out.set_jacobian(3, g);
    }

    std::size_t mode_count() const override { return 1; }
    void initial_modes(std::span<int> modes) const override { modes[0] = start_on_ ? 1 : 0; }
    // One root: where the switch would change, VT + VH while off, VT - VH while on.
    std::size_t root_count() const override { return 1; }
    void roots(const LoadPoint& at, std::span<double> g) const override {
        g[0] = control(at) - (at.modes[0] != 0 ? vt_ - vh_ : vt_ + vh_);
    }
    void cross_root(std::size_t, int direction, std::span<int> modes) const override {
        if (modes[0] == 0 && direction > 0) modes[0] = 1;
        else if (modes[0] != 0 && direction < 0) modes[0] = 0;
    }
    bool settle_modes(const LoadPoint& at, std::span<int> modes) const override {
        const double vc = control(at);
        const int before = modes[0];
        if (vc > vt_ + vh_) modes[0] = 1;
        else if (vc < vt_ - vh_) modes[0] = 0;
        return modes[0] != before;
    }

    Unknown a_, b_, c_, d_;
    double vt_, vh_, gon_, goff_;
    bool start_on_;
    std::string controller_;  // W's controlling source; empty for S
    SourceLoc controller_loc_;
};

// OFF is the default; the keyword is accepted as ngspice writes it.
bool read_start_state(CardReader& reader) {
    const bool on = reader.accept_keyword("on");
    if (!on) reader.accept_keyword("off");
    return on;
}

}  // namespace

std::unique_ptr<Element> build_voltage_switch(CardReader& reader) {
    auto a = reader.next_node("positive node");
    auto b = reader.next_node("negative node");
    auto c = reader.next_node("positive controlling node");
    auto d = reader.next_node("negative controlling node");
    const netlist::Value* model_name = reader.next_value("model name");
    const bool on = read_start_state(reader);
    bool clean = reader.finish();
    if (!a || !b || !c || !d || !model_name || !clean) return nullptr;
    DeviceModelPtr model = reader.context().model(*model_name, "sw", "switch");
    if (!model) return nullptr;
    const ControlledSwitch::Law law{model->get("VT"), model->get("VH"), model->get("RON"), model->get("ROFF"), on};
    return std::make_unique<ControlledSwitch>(reader.context().qualified(reader.name()), reader.loc(), *a, *b, *c, *d,
                                              law);
}

std::unique_ptr<Element> build_current_switch(CardReader& reader) {
    auto a = reader.next_node("positive node");
    auto b = reader.next_node("negative node");
    const netlist::Value* controller = reader.next_value("controlling source name");
    const netlist::Value* model_name = reader.next_value("model name");
    const bool on = read_start_state(reader);
    bool clean = reader.finish();
    if (!a || !b || !controller || !model_name || !clean) return nullptr;
    DeviceModelPtr model = reader.context().model(*model_name, "csw", "current-controlled switch");
    if (!model) return nullptr;
    const ControlledSwitch::Law law{model->get("IT"), model->get("IH"), model->get("RON"), model->get("ROFF"), on};
    return std::make_unique<ControlledSwitch>(reader.context().qualified(reader.name()), reader.loc(), *a, *b,
                                              reader.context().qualified(controller->text), controller->loc, law);
}

}  // namespace gravelsim::elements
