#include "gravelsim/circuit/device_model.hpp"

#include <algorithm>
#include <limits>

namespace gravelsim {

double DeviceModel::get(std::string_view parameter) const {
    for (const auto& [name, value] : values)
        if (name == parameter) return value;
    return std::numeric_limits<double>::quiet_NaN();
}

bool DeviceModel::was_given(std::string_view parameter) const {
    return std::find(given.begin(), given.end(), parameter) != given.end();
}

const std::vector<ModelType>& model_types() {
    constexpr double none = std::numeric_limits<double>::infinity();
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();  // "not given": no default
    static const std::vector<ModelType> types = {
        {"d",
         "junction diode (ngspice level 1)",
         {
             {"IS", 1e-14, "saturation current (A)", {"JS"}},
             {"N", 1.0, "emission coefficient"},
             {"RS", 0.0, "series resistance (ohm)"},
             {"CJO", 0.0, "zero-bias junction capacitance (F)", {"CJ0", "CJ"}},
             {"VJ", 1.0, "junction potential (V)", {"PB"}},
             {"M", 0.5, "grading coefficient", {"MJ"}},
             {"TT", 0.0, "transit time (s)"},
             {"FC", 0.5, "forward-bias depletion capacitance coefficient"},
             {"BV", none, "reverse breakdown voltage (V), none by default"},
             {"IBV", 1e-3, "current at the breakdown voltage (A)"},
             {"NBV", nan, "breakdown emission coefficient, N by default"},
             {"IKF", none, "forward high-injection knee current (A), none by default", {"IK"}},
             {"IKR", none, "reverse high-injection knee current (A), none by default"},
             {"ISR", 0.0, "recombination saturation current (A), none by default"},
             {"NR", 1.0, "recombination emission coefficient"},
             {"EG", 1.11, "activation energy of IS (eV)"},
             {"XTI", 3.0, "saturation current temperature exponent"},
             {"TNOM", nan, "temperature of the nominal values (C), .options tnom= (27) by default"},
         },
         // Noise, sidewall and the temperature coefficients beyond TLEV 0 of ngspice.
         {"KF", "AF", "LEVEL", "TRS", "TRS1", "TRS2", "TBV", "TBV1", "TCV", "TM1", "TM2", "TTT1", "TTT2", "TLEV",
          "TLEVC", "CTA", "CTP", "TPB", "TPHP", "JSW", "CJSW", "CJP", "PHP", "MJSW", "DSKIP"},
         // Vendors' data-sheet figures in PSpice libraries (1N914: IAVE=200m VPK=75 MFG=OnSemi TYPE=silicon).
         {"IAVE", "VPK", "MFG", "TYPE"}},
        {"sw",
         "voltage-controlled switch",
         {
             {"VT", 0.0, "threshold voltage (V)"},
             {"VH", 0.0, "hysteresis half-width (V)"},
             {"RON", 1.0, "on resistance (ohm)"},
             {"ROFF", 1e12, "off resistance (ohm), 1/GMIN by default"},
         },
         {},
         {}},
        {"csw",
         "current-controlled switch",
         {
             {"IT", 0.0, "threshold current (A)"},
             {"IH", 0.0, "hysteresis half-width (A)"},
             {"RON", 1.0, "on resistance (ohm)"},
             {"ROFF", 1e12, "off resistance (ohm), 1/GMIN by default"},
         },
         {}},
        // R, C and L models (ngspice's): a default value, the geometric forms
        // and the temperature coefficients (gravelsim runs at 27 C).
        {"r",
         "resistor",
         {
             {"R", nan, "default resistance (ohm)", {"RES"}},
             {"RSH", nan, "sheet resistance (ohm/square): R = RSH (L - 2 SHORT) / (W - 2 NARROW)"},
             {"NARROW", 0.0, "narrowing of the width on each side (m)"},
             {"SHORT", 0.0, "shortening of the length on each end (m)"},
             {"DEFW", 1e-6, "default width (m)"},
             {"TC1", 0.0, "first-order temperature coefficient (1/K)"},
             {"TC2", 0.0, "second-order temperature coefficient (1/K^2)"},
             {"TCE", 0.0, "exponential temperature coefficient (%/K)"},
             {"TNOM", 27.0, "temperature of the nominal values (C)"},
         },
         {"KF", "AF", "LF", "WF", "EF", "BV_MAX", "NOISY", "LEVEL"},
         {}},
        {"c",
         "capacitor",
         {
             {"CAP", nan, "default capacitance (F)"},
             {"CJ", nan, "junction bottom capacitance (F/m^2): C = CJ (L - SHORT)(W - NARROW) + 2 CJSW (L - SHORT + W - NARROW)"},
             {"CJSW", 0.0, "junction sidewall capacitance (F/m)"},
             {"DEFW", 1e-6, "default width (m)", {"W"}},
             {"DEFL", nan, "default length (m)", {"L"}},
             {"NARROW", 0.0, "narrowing of the width (m)"},
             {"SHORT", 0.0, "shortening of the length (m)"},
             {"TC1", 0.0, "first-order temperature coefficient (1/K)"},
             {"TC2", 0.0, "second-order temperature coefficient (1/K^2)"},
             {"TNOM", 27.0, "temperature of the nominal values (C)"},
         },
         // C: ngspice's flag that the model is a capacitor's.
         {"BV_MAX", "LEVEL", "C"},
         {}},
        {"l",
         "inductor",
         {
             {"IND", nan, "default inductance (H)"},
             {"TC1", 0.0, "first-order temperature coefficient (1/K)"},
             {"TC2", 0.0, "second-order temperature coefficient (1/K^2)"},
             {"TNOM", 27.0, "temperature of the nominal values (C)"},
         },
         // L: ngspice's flag that the model is an inductor's (Xyce reads it as a multiplier).
         {"LEVEL", "L"},
         {}},
    };
    return types;
}

}  // namespace gravelsim
