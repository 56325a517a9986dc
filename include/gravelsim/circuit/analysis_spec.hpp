#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gravelsim/circuit/stamp.hpp"
#include "gravelsim/diag/source_loc.hpp"

namespace gravelsim {

struct TranSpec {
    double tstep = 0;
    double tstop = 0;
    double tstart = 0;
    std::optional<double> tmax;
    bool uic = false;
    SourceLoc loc;
};

// .ic v(node)=value: enforced during the operating point, the initial value under UIC.
struct NodeInitialCondition {
    Unknown node = ground;
    double value = 0;
    SourceLoc loc;
};

enum class SolverChoice { automatic, dense, klu };
// How a linear transient is integrated: `modal` integrates a time-invariant
// network driven by piecewise-linear sources exactly, mode by mode
// (modal_transient.hpp); `bdf` is IDAS; `automatic` takes the modal
// integrator where it applies and its cost estimate is the lower.
enum class IntegratorChoice { automatic, bdf, modal };

// SPICE's abstol of 1 pA is meaningless for a force: a netlist with
// mechanical components gets 1 uN unless .options sets abstol. Measured on
// the study's half car, this halves the steps of the active case and leaves
// every waveform at least as accurate (the forces are then held to 1e-6 N
// instead of to rtol alone, where rtol is relative to ever smaller signals).
inline constexpr double mechanical_abstol = 1e-6;

// .options, with ngspice's defaults.
struct SolverOptions {
    double reltol = 1e-3;
    double abstol = 1e-12;  // currents (forces, in the mechanical analogue)
    bool abstol_given = false;
    double vntol = 1e-6;    // voltages (velocities)
    SolverChoice solver = SolverChoice::automatic;
    IntegratorChoice integrator = IntegratorChoice::automatic;
    // Without .options maxsteps the limit grows with the run (see transient_support.cpp).
    long max_steps = 5'000'000;
    bool max_steps_given = false;
    // More .tran output rows than this is an error before anything runs.
    std::size_t max_rows = 10'000'000;
    // The DC Newton iteration of a nonlinear network (ngspice's names and defaults):
    double gmin = 1e-12;  // conductance across every nonlinear junction, and gmin stepping's target
    long itl1 = 100;      // Newton iterations before gmin stepping
    long gmin_steps = 10; // gmin stepping: the most steps from 1e-3 down to gmin
    long src_steps = 10;  // source stepping: steps of the first ramp
};

// The numeric options .options sets (reltol abstol vntol gmin maxsteps maxrows
// itl1 gminsteps srcsteps), `key` in lower case: whether it is one, and
// setting one, with an empty string or the reason `value` is refused (not
// positive; a count not a whole number). One rule for the .options card and
// for a caller of the library (solver_options.cpp).
bool is_solver_option(std::string_view key);
std::string set_solver_option(SolverOptions& o, std::string_view key, double value);

// .ac dec|oct|lin N FSTART FSTOP (ngspice syntax).
struct AcSpec {
    enum class Sweep { dec, oct, lin };
    Sweep sweep = Sweep::dec;
    long points = 10;
    double fstart = 1;
    double fstop = 1;
    // .options wavelength=L adds a speed column v = f * L: a road of that
    // wavelength excites frequency f at speed v.
    std::optional<double> wavelength;
    SourceLoc loc;
};

// .step param NAME ... (LTspice syntax): the values one parameter takes in a
// sweep. Several .step cards form a grid, the first varying slowest.
struct StepAxis {
    std::string name;  // lower-case
    std::vector<double> values;
    SourceLoc loc, name_loc;
};

// .dc SRC START STOP STEP [SRC2 START2 STOP2 STEP2] (ngspice syntax): the
// DC transfer curve over independent V and I sources, TEMP or a .param
// (PARAM NAME, gravelsim's extension), the first axis varying fastest
// (analysis/dc_sweep.hpp lays out its points).
struct DcAxis {
    // A source is set on the built network; TEMP and PARAM are spent when the
    // elements are built, so each of their values is an elaboration of its own.
    enum class Kind { source, temperature, parameter };
    Kind kind = Kind::source;
    std::string source;  // lower-case: flattened element name, "temp", or the parameter's name
    double start = 0, stop = 0, step = 0;  // step != 0 and towards stop (the elaborator's checks)
    SourceLoc loc;
};

struct DcSpec {
    std::vector<DcAxis> axes;  // 1 or 2; axes[0] is the inner sweep
    [[nodiscard]] bool reelaborates() const {
        for (const DcAxis& a : axes)
            if (a.kind != DcAxis::Kind::source) return true;
        return false;
    }
    SourceLoc loc;
};

struct AnalysisSpec {
    std::optional<TranSpec> tran;
    std::optional<DcSpec> dc;
    std::optional<AcSpec> ac;
    // .psd dec|oct|lin N FSTART FSTOP: the random-vibration analysis's
    // printed grid (its .meas psd integrate adaptively, off this grid).
    std::optional<AcSpec> psd;
    bool op = false;
    bool modes = false;
    SourceLoc op_loc, modes_loc;
    std::vector<NodeInitialCondition> initial_conditions;
    // .nodeset: where the DC operating point's Newton starts (a network
    // with several operating points settles on the one near them).
    std::vector<NodeInitialCondition> nodesets;
    SolverOptions options;
    std::vector<StepAxis> steps;  // empty: one run, no sweep
};

}  // namespace gravelsim
