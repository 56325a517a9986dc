#pragma once
// Builders of every element kind; the registration list (element_registry.cpp) names them.
#include <limits>
#include <memory>

#include "gravelsim/elements/build_context.hpp"
#include "gravelsim/expr/expr.hpp"
#include "source_spec.hpp"

namespace gravelsim::elements {

std::unique_ptr<Element> build_resistor(CardReader& reader);
std::unique_ptr<Element> build_capacitor(CardReader& reader);
std::unique_ptr<Element> build_inductor(CardReader& reader);
std::unique_ptr<Element> build_mutual_inductance(CardReader& reader);
std::unique_ptr<Element> build_voltage_source(CardReader& reader);
std::unique_ptr<Element> build_current_source(CardReader& reader);
std::unique_ptr<Element> build_vcvs(CardReader& reader);
std::unique_ptr<Element> build_vccs(CardReader& reader);
std::unique_ptr<Element> build_cccs(CardReader& reader);
std::unique_ptr<Element> build_ccvs(CardReader& reader);
std::unique_ptr<Element> build_behavioural_source(CardReader& reader);
std::unique_ptr<Element> build_diode(CardReader& reader);
std::unique_ptr<Element> build_voltage_switch(CardReader& reader);
std::unique_ptr<Element> build_current_switch(CardReader& reader);
std::unique_ptr<Element> build_tyre(CardReader& reader);
// spring/damper NAME a b curve=...: a measured characteristic (tabulated.cpp).
std::unique_ptr<Element> build_tabulated_spring(CardReader& reader, Unknown a, Unknown b);
std::unique_ptr<Element> build_tabulated_damper(CardReader& reader, Unknown a, Unknown b);
// force NAME on against F={expr}: a B-source current into `on` (behavioural_source.cpp).
std::unique_ptr<Element> make_behavioural_force(CardReader& reader, Unknown on, Unknown against,
                                                const netlist::Value& law);
std::unique_ptr<Element> build_stop(CardReader& reader);
// E and G with VALUE={expr} (behavioural_source.cpp).
bool has_value_expression(const CardReader& reader);
std::unique_ptr<Element> build_value_source(CardReader& reader, bool voltage);
// A source whose law is an expression tree built by the caller (POLY).
std::unique_ptr<Element> make_law_source(CardReader& reader, Unknown a, Unknown b, const expr::Node& law,
                                         bool voltage, const char* kind);
// E and G with ngspice's TABLE {expr} = (x, y) ... form (table_source.cpp).
bool has_table_form(const CardReader& reader);
std::unique_ptr<Element> build_table_source(CardReader& reader, Unknown a, Unknown b, bool voltage);
// E, F, G, H with ngspice's POLY(n) form, after the output nodes (polynomial_source.cpp).
bool has_polynomial_form(const CardReader& reader);
std::unique_ptr<Element> build_polynomial_source(CardReader& reader, Unknown a, Unknown b);

// Mechanical components (mechanical.cpp, body.cpp, delay_line.cpp).
std::unique_ptr<Element> build_mass(CardReader& reader);
std::unique_ptr<Element> build_spring(CardReader& reader);
std::unique_ptr<Element> build_damper(CardReader& reader);
std::unique_ptr<Element> build_inerter(CardReader& reader);
std::unique_ptr<Element> build_force(CardReader& reader);
std::unique_ptr<Element> build_velocity(CardReader& reader);
std::unique_ptr<Element> build_displacement(CardReader& reader);
std::unique_ptr<Element> build_road_force(CardReader& reader);
std::unique_ptr<Element> build_body(CardReader& reader);
// body NAME n1 ... nk m= [Ixx=] [Iyy=] at=(...): the body in the plane of the road (plane_body.cpp).
std::unique_ptr<Element> build_plane_body(CardReader& reader);
std::unique_ptr<Element> build_actuator(CardReader& reader);
std::unique_ptr<Element> build_anti_roll_bar(CardReader& reader);
std::unique_ptr<Element> build_delay_line(CardReader& reader);
std::unique_ptr<Element> build_transmission_line(CardReader& reader);

// The electrical elements the mechanical ones map onto; `kind` names the
// component in messages ("spring", not "inductor").
// G: a current gm * (v(c) - v(d)) from a through the source to b.
std::unique_ptr<Element> make_vccs(std::string name, SourceLoc loc, Unknown a, Unknown b, Unknown c, Unknown d,
                                   double gm, const char* kind);
// What a mechanical card is (element.hpp), for its element to report to the
// model checks: its kind, nodes and coefficient (NaN where it is no one number).
MechanicalPart mechanical_part(MechanicalPart::Kind kind, Unknown a, Unknown b,
                               double value = std::numeric_limits<double>::quiet_NaN());
// `part`, where given, is the mechanical component the element stands for,
// which it reports to the model checks (a passive element's nodes and value
// are the part's; a source's part comes whole, with the road it samples).
std::unique_ptr<Element> make_conductance(std::string name, SourceLoc loc, Unknown a, Unknown b, double g,
                                          const char* kind, std::optional<MechanicalPart::Kind> part = std::nullopt);
std::unique_ptr<Element> make_capacitor(std::string name, SourceLoc loc, Unknown a, Unknown b, double c,
                                        std::optional<double> ic, const char* kind,
                                        std::optional<MechanicalPart::Kind> part = std::nullopt);
std::unique_ptr<Element> make_inductor(std::string name, SourceLoc loc, Unknown a, Unknown b, Unknown branch,
                                       double l, std::optional<double> ic, const char* kind,
                                       std::optional<MechanicalPart::Kind> part = std::nullopt);
struct SourcePart {
    MechanicalPart part;
    std::optional<RoadSampling> road;
};
std::unique_ptr<Element> make_voltage_source(std::string name, SourceLoc loc, Unknown a, Unknown b, Unknown branch,
                                             SourceSpec spec, const char* kind,
                                             std::optional<SourcePart> part = std::nullopt);
// A mass to ground that also carries its weight m*g (g > 0 pulls the node down).
std::unique_ptr<Element> make_weighted_mass(std::string name, SourceLoc loc, Unknown node, double m, double g);
std::unique_ptr<Element> make_current_source(std::string name, SourceLoc loc, Unknown a, Unknown b, SourceSpec spec,
                                             const char* kind, std::optional<SourcePart> part = std::nullopt);
// The unknown X(t) = x(node), the node's displacement since t = 0, for
// expressions that read x(node): created with its integrator on first use
// (displacement_integrator.cpp).
Unknown displacement_unknown(Circuit& circuit, Unknown node, SourceLoc loc);
// An actuator's limited force: v(control) clipped to [-limit, limit], pushing `on` (saturated_force.cpp).
std::unique_ptr<Element> make_saturated_force(std::string name, SourceLoc loc, Unknown on, Unknown against,
                                              Unknown control, double limit);

}  // namespace gravelsim::elements
