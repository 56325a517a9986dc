#pragma once
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gravelsim/circuit/frequency_terms.hpp"
#include "gravelsim/circuit/nonlinear_load.hpp"
#include "gravelsim/circuit/stamp.hpp"
#include "gravelsim/diag/source_loc.hpp"

namespace gravelsim {

class Circuit;
class Diagnostics;
class DelayedSignals;
class Waveform;

// A road sampled at an axle (a displacement or roadforce card's road=): the
// .road's name, the speed, the offset and the highest frequency the road
// excites at that speed (Hz; 0 for a road without one, a bump).
// `side` is "left" or "right" on a two-path road, empty on a one-path one;
// `patch` the contact length averaged over (m, 0 for a point contact);
// `repeats_after` the distance after which the road repeats (m, 0: never).
struct RoadSampling {
    std::string road;
    double speed = 0.0, offset = 0.0, frequency = 0.0;
    std::string side;
    double patch = 0.0, repeats_after = 0.0;
};

// What a mechanical component is, beside its electrical analogue: the model
// checks (include/gravelsim/checks/model_checks.hpp) read a vehicle through
// it (which node is a wheel, which spring a tyre, which mass weighs).
struct MechanicalPart {
    enum class Kind { mass, body, spring, damper, inerter, tyre, stop, force, velocity, displacement, road_force };
    Kind kind = Kind::mass;
    // The card's nodes in the card's order: a mass's node (and ground), a
    // body's front and rear, a tyre's wheel and road, a stop's upper and
    // lower, a source's node and reference (a force's `on` and `against`).
    Unknown a = ground, b = ground;
    // The card's coefficient where it is one number: m, k (a spring, tyre or
    // road force) or b (a damper); NaN for a curve or a law.
    double value = std::numeric_limits<double>::quiet_NaN();
    double gravity = 0.0;            // g= of a mass or body; 0 without a weight
    bool starts_only_under_uic = false;  // x0= or f0= of a linear spring
    const RoadSampling* road = nullptr;  // the element's own, where it samples a road
};

// What the pre-solve checks need to know of an element's terminals.
class TopologyGraph {
public:
    virtual ~TopologyGraph() = default;
    // The element conducts at DC between a and b and ties their voltages
    // together at every instant (R, V, E, H).
    virtual void dc_path(Unknown a, Unknown b, const class Element& by) = 0;
    // The element fixes v(a) - v(b) (V, E, H): a loop of these makes the system singular.
    virtual void voltage_constraint(Unknown a, Unknown b, const class Element& by) = 0;
    // An inductor (spring): a short at DC, but it does not fix its nodes'
    // voltages in a transient; a node reached only by these and current
    // sources has no determined voltage (an index-2 network).
    virtual void inductive(Unknown a, Unknown b, const class Element& by) = 0;
    // A capacitor (mass, inerter, body): it gives its nodes a voltage state.
    virtual void capacitive(Unknown a, Unknown b, const class Element& by) = 0;
    // The element only injects current at the node (current sources, controlled currents, control inputs).
    virtual void touches(Unknown node, const class Element& by) = 0;
    // An expression of the element reads v(node) at `where` (a B source's
    // probe, a force law's x()). Reading is no connection: a node that is
    // only read is misspelt or missing. For the DC checks the element's
    // output conducts as if from `node` to `towards` (whether it determines
    // the node is Newton's to find out).
    virtual void reads(Unknown node, const class Element& by, SourceLoc /*where*/, Unknown towards) {
        dc_path(node, towards, by);
    }

    // What the model checks ask besides (checks/model_checks.hpp); the
    // defaults keep the graphs that need only the calls above unchanged.
    // A control input: the element reads v(node) (E, G, S, a delay line's
    // sense=v()) without any current flowing there, which connects nothing.
    virtual void senses(Unknown node, const class Element& by) { touches(node, by); }
    // An independent source (V, I, force, velocity, displacement, roadforce)
    // between a and b, besides what its terminals are above.
    virtual void source(Unknown /*a*/, Unknown /*b*/, const class Element& /*by*/) {}
    // The element is this mechanical component (a keyword card's).
    virtual void mechanical(const MechanicalPart& /*part*/, const class Element& /*by*/) {}
};

// A signal that is a fixed linear function of the unknowns, plus optionally
// a known time function (the current of an independent source): what a
// delay line can sense exactly from the stored solution history.
struct LinearSignal {
    std::vector<std::pair<Unknown, double>> terms;
    const class Element* source = nullptr;  // adds source_gain * source->current(t)
    double source_gain = 0.0;

    void add(const LinearSignal& other, double factor);
    [[nodiscard]] double state_value(std::span<const double> x) const;
};

// A point of a .dc sweep: an independent source held at `value` instead of
// its own DC value (MnaSystem::sources scales its add_source_weights).
struct SweptSource {
    const class Element* source = nullptr;
    double value = 0;
};

// Context for source evaluation: the time and, for delayed elements, the
// accepted solution history.
struct SourceContext {
    double t = 0;
    const DelayedSignals* history = nullptr;
    bool operating_point = false;  // a DC operating point, not an instant of a transient
    // Which time derivative of B(t) to add (0: B itself). Index reduction
    // needs the derivatives of the sources that fix a state.
    int derivative = 0;
    // At a .dc sweep's point, the swept sources' values (empty otherwise).
    std::span<const SweptSource> swept = {};
};

// One flattened circuit element. Elements only describe themselves: their
// constant G/C stamps, their source terms B(t), their breakpoints, the current
// through them. They never integrate (the analyses do).
class Element {
public:
    Element(std::string name, SourceLoc loc) : name_(std::move(name)), loc_(loc) {}
    virtual ~Element() = default;
    Element(const Element&) = delete;
    Element& operator=(const Element&) = delete;

    // Flattened, lower-case name ("r1", "x1.ls").
    [[nodiscard]] const std::string& name() const { return name_; }
    [[nodiscard]] SourceLoc loc() const { return loc_; }
    // Human-readable kind for messages ("resistor", "voltage source").
    [[nodiscard]] virtual const char* kind() const = 0;

    virtual void stamp(Stamper& stamper) const = 0;
    // The nonlinear part of the element (nullptr for a linear element, whose
    // stamp() says everything): evaluated at every Newton iteration.
    [[nodiscard]] virtual const NonlinearLoad* nonlinear() const { return nullptr; }
    // The terms beyond the loads' linearisation that small-signal (AC)
    // analysis needs, and the DC operating point of a delay line
    // (frequency_terms.hpp); nullptr for most elements.
    [[nodiscard]] virtual const FrequencyTerms* frequency_terms() const { return nullptr; }
    [[nodiscard]] virtual bool has_sources() const { return false; }
    virtual void add_sources(const SourceContext& /*ctx*/, SourceVector& /*b*/) const {}
    // The source terms are straight lines in time between the element's
    // breakpoints (a DC, PULSE or PWL source, a constant weight), so the
    // modal integrator can integrate them exactly.
    [[nodiscard]] virtual bool sources_piecewise_linear() const { return !has_sources(); }
    // An element whose source terms are one waveform times constant weights
    // on B's rows (a V or I source): the waveform, else nullptr. The modal
    // integrator then takes the waveform's exponential terms
    // (Waveform::piece) through the weights.
    [[nodiscard]] virtual const Waveform* source_waveform() const { return nullptr; }
    // The weights: add_sources at a waveform value of 1, in a transient.
    virtual void add_source_weights(SourceVector& /*b*/) const {}
    virtual void add_breakpoints(double /*tstart*/, double /*tstop*/, std::vector<double>& /*out*/) const {}
    // The fastest repetition of the element's sources (Hz), 0 if none.
    [[nodiscard]] virtual double highest_frequency() const { return 0.0; }
    virtual void describe_topology(TopologyGraph& graph) const = 0;

    // Links to elements named on the card (the V source controlling F/H),
    // after every element exists.
    virtual void resolve(const Circuit& /*circuit*/, Diagnostics& /*diags*/) {}

    // Under UIC, an element with IC= starts its own state there, whatever
    // its nodes' voltages (as in ngspice, where two capacitors in parallel
    // with different IC= share their charge at once): it adds to `charge`
    // (the rows of C x) the difference between its IC= and what its C stamp
    // gives for the starting unknowns x0.
    virtual void add_initial_charge(std::span<const double> /*x0*/, std::span<double> /*charge*/) const {}

    // Current through the element in SPICE's direction (into the first
    // terminal, through the element, out of the second); nullopt if the
    // element has no single through current. An independent current source
    // honours ctx.derivative (its current is a known time function).
    [[nodiscard]] virtual std::optional<double> current(const SolutionView& s, const SourceContext& ctx) const = 0;
    // False for elements with no single through current (a rigid body):
    // i() and p() of them are refused.
    [[nodiscard]] virtual bool has_through_current() const { return true; }
    // current() reads x'(t) (a capacitor's C dv/dt).
    [[nodiscard]] virtual bool current_needs_rates() const { return false; }
    // The two terminals whose voltage difference pairs with current().
    [[nodiscard]] virtual std::pair<Unknown, Unknown> terminals() const = 0;
    // current() as a LinearSignal, for elements whose current is one (all
    // but the capacitor, whose C dv/dt would need second derivatives).
    [[nodiscard]] virtual std::optional<LinearSignal> linear_current() const { return std::nullopt; }
    // A delayed element: the signal it senses and the delay, so the
    // integrator keeps that signal's history and bounds its steps.
    struct DelaySpec {
        const LinearSignal* sense;
        double delay;
    };
    [[nodiscard]] virtual std::optional<DelaySpec> delay_spec() const { return std::nullopt; }
    // The branch-current unknown, for elements that have one (V, L, E, H).
    [[nodiscard]] virtual std::optional<Unknown> branch() const { return std::nullopt; }

private:
    std::string name_;
    SourceLoc loc_;
};

}  // namespace gravelsim
