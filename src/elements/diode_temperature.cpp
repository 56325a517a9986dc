// The diode card at its device temperature, as ngspice 39 moves it from
// TNOM (its default TLEV = TLEVC = 0 laws; TCV, TRS, TTT and the other
// temperature coefficients are not modelled):
//   IS(T)  = IS  e^((T/Tnom - 1) EG / (N Vt))  (T/Tnom)^(XTI/N)
//   ISR(T) = ISR e^((T/Tnom - 1) EG / (NR Vt)) (T/Tnom)^(XTI/NR)
//   VJ and CJO through silicon's band gap Eg(T) = 1.16 - 7.02e-4 T^2/(T + 1108),
// referred to 300.15 K (SPICE's classic depletion temperature law), and the
// breakdown knee matched to IBV again at the new IS.
#include <cmath>
#include <numbers>

#include "diode_law.hpp"

namespace gravelsim::elements {
namespace {

constexpr double boltzmann = 1.38064852e-23;  // J/K, the value ngspice uses
constexpr double charge = 1.6021766208e-19;   // C
constexpr double celsius_zero = 273.15;
constexpr double reference_kelvin = 300.15;  // where the band-gap law is referred

double thermal_voltage(double kelvin) { return boltzmann / charge * kelvin; }

// The junction potential's temperature term: twice the Fermi levels' shift
// from reference_kelvin, from the intrinsic density's T^1.5 and the band gap.
double potential_shift(double kelvin) {
    const double gap = 1.16 - 7.02e-4 * kelvin * kelvin / (kelvin + 1108);
    const double reference_gap_term = 1.1150877 / (boltzmann * 2 * reference_kelvin);
    const double gap_term = -gap / (2 * boltzmann * kelvin) + reference_gap_term;
    return -2 * thermal_voltage(kelvin) * (1.5 * std::log(kelvin / reference_kelvin) + charge * gap_term);
}

struct Depletion {
    double vj, cjo;
};

// VJ and CJO at `kelvin`, given at `nominal` (both through the potential
// at reference_kelvin; CJO also by 4e-4/K).
Depletion depletion_at(double vj, double cjo, double m, double kelvin, double nominal) {
    const double reference_vj = (vj - potential_shift(nominal)) / (nominal / reference_kelvin);
    const double old_spread = (vj - reference_vj) / reference_vj;
    const double reference_cjo = cjo / (1 + m * (4e-4 * (nominal - reference_kelvin) - old_spread));
    const double new_vj = potential_shift(kelvin) + kelvin / reference_kelvin * reference_vj;
    const double new_spread = (new_vj - reference_vj) / reference_vj;
    return {new_vj, reference_cjo * (1 + m * (4e-4 * (kelvin - reference_kelvin) - new_spread))};
}

double saturation_at(double is, double n, double eg, double xti, double kelvin, double nominal) {
    const double ratio = kelvin / nominal;
    return is * std::exp((ratio - 1) * eg / (n * thermal_voltage(kelvin)) + xti / n * std::log(ratio));
}

// The voltage `knee` of the breakdown exponential -IS e^(-(knee + vd)/Vtb)
// that puts IBV through the junction at vd = -BV: ngspice's fixed-point
// iteration, to `reltol` of IBV. Below IS BV / Vt, IBV is unreachable and the
// knee stays at BV.
double matched_breakdown(double bv, double ibv, double is, double vt, double vtb, double reltol) {
    if (!std::isfinite(bv) || ibv < is * bv / vt) return bv;
    const double tolerance = reltol * ibv;
    double knee = bv - vtb * std::log(1 + ibv / is);
    for (int iteration = 0; iteration < 25; ++iteration) {
        knee = bv - vtb * std::log(ibv / is + 1 - knee / vt);
        const double reached = is * (std::exp((bv - knee) / vtb) - 1 + knee / vt);
        if (std::abs(reached - ibv) <= tolerance) break;
    }
    return knee;
}

}  // namespace

DiodeJunction diode_junction(const DiodeModelCard& card, const DiodeInstance& instance, double gmin, double reltol) {
    const double kelvin = instance.temperature_celsius + celsius_zero;
    const double nominal = card.tnom_celsius + celsius_zero;
    const double scale = instance.area * instance.multiplier;
    const double vt = thermal_voltage(kelvin);
    const Depletion depletion = depletion_at(card.vj, card.cjo, card.m, kelvin, nominal);
    DiodeJunction j{};
    j.vt = vt;
    j.vte = card.n * vt;
    j.is = scale * saturation_at(card.is, card.n, card.eg, card.xti, kelvin, nominal);
    j.isr = card.isr > 0 ? scale * saturation_at(card.isr, card.nr, card.eg, card.xti, kelvin, nominal) : 0.0;
    j.vtr = card.nr * vt;
    j.ikf = scale * card.ikf;
    j.ikr = scale * card.ikr;
    j.vtb = card.nbv * vt;
    j.knee = matched_breakdown(card.bv, card.ibv * instance.multiplier, j.is, vt, j.vtb, reltol);
    j.vj = depletion.vj;
    j.m = card.m;
    j.cjo = scale * depletion.cjo;
    j.fc = card.fc;
    j.tt = card.tt;
    j.gmin = gmin;
    j.critical = j.vte * std::log(j.vte / (std::numbers::sqrt2 * j.is));
    j.rs = card.rs / scale;
    return j;
}

}  // namespace gravelsim::elements
