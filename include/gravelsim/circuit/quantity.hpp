#pragma once
// What a .print column, an input or a parameter measures, named by the
// mechanical reading of the mobility analogy (velocity is a voltage, force
// a current): enough for an FMU to declare each variable's unit.
#include <string_view>

namespace gravelsim {

enum class Quantity {
    unknown,               // an expression whose unit is not one quantity's (a product, a function)
    velocity,              // v(): m/s, V
    force,                 // i(): N, A
    displacement,          // x(): m, V·s
    acceleration,          // a(): m/s2, V/s
    angular_velocity,      // v() of a plane body's pitch or roll coordinate: rad/s
    angle,                 // x() of one: rad
    angular_acceleration,  // a() of one: rad/s2
    power,                 // p(): W
    energy,                // e(): J
    ratio,                 // contact(): 1 or 0
    time,                  // airtime(): s
};

// The quantity's SI unit as FMI and Modelica spell it ("m/s2", "N"), in a
// mechanical network (one with a keyword card) or an electrical one; empty
// for unknown.
std::string_view unit_of(Quantity quantity, bool mechanical);

// The quantity of the probe function v, i, x, a, p, e (or Xyce's w),
// contact or airtime; `angular` for a node that is a plane body's pitch or
// roll. unknown for any other name.
Quantity probe_quantity(std::string_view function, bool angular);

}  // namespace gravelsim
