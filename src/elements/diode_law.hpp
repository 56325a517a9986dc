#pragma once
// The junction diode's law (ngspice's level 1): the model card and the
// instance turned into one junction at its temperature, and that junction's
// current and charge with their first and second derivatives. Pure
// functions, so the element only scatters what they return and a test can
// hold the derivatives against the values.
#include <limits>

namespace gravelsim::elements {

// The .model D card's values as written (canonical names), and what the
// instance adds. Infinite IKF, IKR and BV mean "not given"; NBV and TNOM
// are already resolved to their defaults (N, the circuit's TNOM).
struct DiodeModelCard {
    double is, n, rs, cjo, vj, m, tt, fc;
    double bv, ibv, nbv;
    double ikf, ikr;
    double isr, nr;
    double eg, xti, tnom_celsius;
};
struct DiodeInstance {
    double area = 1.0;
    double multiplier = 1.0;          // M: that many junctions in parallel
    double temperature_celsius = 27;  // TEMP, or the circuit's plus DTEMP
};

// One junction at its temperature, area and multiplier applied: what the
// equations read. Currents scale with AREA * M except IBV (with M only, as
// ngspice 39 does); RS divides by AREA * M; GMIN never scales.
struct DiodeJunction {
    double vt;       // kT/q at the device temperature
    double vte;      // N Vt
    double is;       // saturation current at T
    double isr;      // recombination saturation current at T (0: none)
    double vtr;      // NR Vt
    double ikf;      // forward knee (inf: none)
    double ikr;      // reverse knee (inf: none)
    double knee;     // the breakdown exponential's voltage, matched to IBV at -BV (inf: no BV)
    double vtb;      // NBV Vt
    double vj;       // junction potential at T
    double m;        // grading coefficient
    double cjo;      // zero-bias depletion capacitance at T
    double fc;       // depletion linearised above FC VJ
    double tt;       // transit time
    double gmin;
    double critical;  // ngspice's Vcrit = Vte ln(Vte / (sqrt 2 IS)), where limiting starts
    double rs;        // series resistance (0: none)
};

// Temperature, area and multiplier applied to the card; `reltol` is the
// tolerance of the breakdown match.
DiodeJunction diode_junction(const DiodeModelCard& card, const DiodeInstance& instance, double gmin, double reltol);

// A value with its first and second derivative by the junction voltage.
struct Curve {
    double value = 0, slope = 0, curvature = 0;
};

// The junction current by region, without GMIN's (which the element adds in
// parallel): forward (vd >= -3 Vte) diffusion plus recombination, reverse,
// breakdown; forward bent by IKF, reverse and breakdown by IKR.
Curve junction_current(const DiodeJunction& j, double vd);

// dQ/dvd and d2Q/dvd2 of the junction charge: depletion plus TT times the
// junction current with GMIN's (`current` is junction_current at vd).
struct Capacitance {
    double value = 0, slope = 0;
};
Capacitance junction_capacitance(const DiodeJunction& j, double vd, const Curve& current);

}  // namespace gravelsim::elements
