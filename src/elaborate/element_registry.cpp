#include "../elements/builders.hpp"
#include "gravelsim/elements/build_context.hpp"
#include "gravelsim/util/suggest.hpp"

namespace gravelsim {

// Every element kind gravelsim knows, in one greppable list.
const std::vector<ElementKind>& element_kinds() {
    static const std::vector<ElementKind> kinds = {
        {"r", false, "Rname n+ n- value", "resistor (ohm); mechanical: 1/damping", elements::build_resistor},
        {"c", false, "Cname n+ n- value [IC=v]", "capacitor (F); mechanical: mass to ground", elements::build_capacitor},
        {"l", false, "Lname n+ n- value [IC=i]", "inductor (H); mechanical: spring 1/k", elements::build_inductor},
        {"k", false, "Kname L1 L2 [L3 ...] k", "mutual inductance k sqrt(Li Lj) between inductors",
         elements::build_mutual_inductance},
        {"v", false, "Vname n+ n- [DC] v [AC mag [ph]] [SIN|PULSE|PWL|EXP|SFFM(...)]", "voltage source",
         elements::build_voltage_source},
        {"i", false, "Iname n+ n- [DC] i [AC mag [ph]] [SIN|PULSE|PWL|EXP|SFFM(...)]", "current source; mechanical: force",
         elements::build_current_source},
        {"e", false, "Ename n+ n- nc+ nc- gain", "voltage-controlled voltage source", elements::build_vcvs},
        {"g", false, "Gname n+ n- nc+ nc- gm", "voltage-controlled current source", elements::build_vccs},
        {"f", false, "Fname n+ n- Vctrl gain", "current-controlled current source", elements::build_cccs},
        {"h", false, "Hname n+ n- Vctrl r", "current-controlled voltage source", elements::build_ccvs},
        {"b", false, "Bname n+ n- I={expr} | V={expr}", "behavioural (nonlinear) source",
         elements::build_behavioural_source},
        {"d", false, "Dname anode cathode model [area] [OFF] [AREA=a] [M=m] [TEMP=t] [DTEMP=dt]", "junction diode (.model NAME D(...))",
         elements::build_diode},
        {"t", false, "Tname n1 n2 n3 n4 Z0=z TD=t (or F=f [NL=n])", "lossless transmission line (ngspice's T)",
         elements::build_transmission_line},
        {"s", false, "Sname n+ n- nc+ nc- model [ON|OFF]", "voltage-controlled switch (.model NAME SW(...))",
         elements::build_voltage_switch},
        {"w", false, "Wname n+ n- Vctrl model [ON|OFF]", "current-controlled switch (.model NAME CSW(...))",
         elements::build_current_switch},
        // Mechanical components in SI units (mobility analogy), mapped in elements/mechanical.cpp.
        {"mass", true, "mass NAME node m=kg", "mass to the inertial ground (capacitor m)", elements::build_mass},
        {"spring", true, "spring NAME a b (k=N/m [x0=m | f0=N] | curve=(d,f ...) [x0=m] [interp=pchip])",
         "spring (inductor 1/k; with curve= a measured characteristic)", elements::build_spring},
        {"damper", true, "damper NAME a b (b=N*s/m | curve=(v,f ...) [interp=pchip])",
         "viscous damper (conductance b; with curve= a measured characteristic)", elements::build_damper},
        {"inerter", true, "inerter NAME a b m=kg", "inerter (capacitor m between a and b)", elements::build_inerter},
        {"force", true, "force NAME on against F | SIN(...) | PULSE(...) | PWL(...) | F={expr}",
         "force source (current source into `on`)", elements::build_force},
        {"velocity", true, "velocity NAME node ref v | SIN(...) | ...", "velocity source (voltage source)",
         elements::build_velocity},
        {"displacement", true,
         "displacement NAME node ref (y | SIN(...) | road=R speed=m/s [offset=m] [side=left|right] [patch=m])",
         "displacement source (voltage source dy/dt)", elements::build_displacement},
        {"roadforce", true, "roadforce NAME on against road=R speed=m/s k=N/m [offset=m] [side=left|right] [patch=m]",
         "road force k*y(t) through a spring (Norton form)", elements::build_road_force},
        {"body", true,
         "body NAME front rear m=kg af=m ar=m (I=kg*m^2 | R=m | decoupled=1) | "
         "body NAME n1 ... nk m=kg [Ixx=kg*m^2] [Iyy=kg*m^2] at=(x1,y1 ... xk,yk) [Ixy=kg*m^2] [g=m/s^2]",
         "rigid body: a beam on two axles (bicycle model), or heave, pitch and roll seen at k points",
         elements::build_body},
        {"antiroll", true, "antiroll NAME left_wheel left_corner right_wheel right_corner k=N*m/rad lever=m",
         "anti-roll bar across an axle (inductor on the difference of the two suspension deflections)",
         elements::build_anti_roll_bar},
        {"tyre", true, "tyre NAME wheel road k=N/m [b=N*s/m] [n=1]",
         "tyre that only pushes, lifts off and touches down (ElastoGap contact)", elements::build_tyre},
        {"stop", true, "stop NAME upper lower gap=m k=N/m [b=N*s/m] [n=1]",
         "bump or rebound stop (ElastoGap contact after the gap closes)", elements::build_stop},
        {"actuator", true, "actuator NAME on against sense=EXPR [delay=s] [gain=g] [lag=s]",
         "delayed controlled force (active suspension)", elements::build_actuator},
        {"delay", true, "delay NAME n+ n- sense=EXPR [delay=s] [gain=g]", "delay line (delayed controlled voltage)",
         elements::build_delay_line},
    };
    return kinds;
}

const ElementKind* find_element_kind(std::string_view first_token_lower) {
    // Keywords match whole words first, so `mass` is not read as an M element.
    for (const auto& kind : element_kinds()) {
        if (kind.keyword && first_token_lower == kind.key) return &kind;
    }
    if (first_token_lower.empty()) return nullptr;
    for (const auto& kind : element_kinds()) {
        if (!kind.keyword && kind.key.size() == 1 && first_token_lower[0] == kind.key[0]) return &kind;
    }
    return nullptr;
}

}  // namespace gravelsim
