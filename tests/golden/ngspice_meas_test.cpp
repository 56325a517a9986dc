// .meas cross-checked against ngspice: the same netlist run by `ngspice -b`,
// whose console prints each result as "name = value" (7 digits). ngspice
// measures on its own time points (here at most 10 us apart, as gravelsim's
// rows), so results differ by the interpolation between points, not more.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "support/measure.hpp"
#include "support/ngspice_runner.hpp"

namespace gravelsim {
namespace {

using test_support::measure;
using test_support::Measured;

struct NgspiceMeasures {
    std::map<std::string, double> values;
    std::string log;
};

// nullopt where ngspice is not installed.
std::optional<NgspiceMeasures> ngspice_measures(const std::string& netlist) {
    auto ngspice = test_support::find_ngspice();
    if (!ngspice) return std::nullopt;
    test_support::detail::ScratchDir scratch;
    const auto path = scratch.path() / "circuit.cir";
    const auto log_path = scratch.path() / "ngspice.log";
    std::ofstream(path) << netlist;
    const int status = test_support::detail::run_batch(*ngspice, path, log_path);
    NgspiceMeasures out;
    out.log = test_support::detail::read_text(log_path);
    if (status != 0) throw std::runtime_error("ngspice exited with " + std::to_string(status) + ":\n" + out.log);
    static const std::regex result(R"(^\s*(\w+)\s+=\s+([-+0-9.eE]+))");
    std::stringstream lines(out.log);
    for (std::string line; std::getline(lines, line);) {
        std::smatch m;
        if (std::regex_search(line, m, result)) out.values[m[1]] = std::stod(m[2]);
    }
    return out;
}

const char* const tran_netlist = R"(RC charging and a sine source
V1 in 0 1
R1 in out 1k
C1 out 0 1u IC=0
V2 s 0 SIN(0.5 2 500)
R2 s 0 1k
.tran 10u 5m 0 10u UIC
.options reltol=1e-6
.meas tran t50 WHEN v(out)=0.5
.meas tran trise TRIG v(out) VAL=0.1 RISE=1 TARG v(out) VAL=0.9 RISE=1
.meas tran vat FIND v(out) AT=1m
.meas tran q INTEG v(out) FROM=0 TO=3m
.meas tran srms RMS v(s) FROM=1m TO=3m
.meas tran savg AVG v(s) FROM=1m TO=3m
.meas tran spp PP v(s)
.meas tran sr2 WHEN v(s)=1.5 RISE=2
.meas tran sfl WHEN v(s)=1.5 FALL=LAST
.meas tran never WHEN v(out)=2
.end
)";

TEST(NgspiceMeasure, TranCrossingsValuesAndStatisticsAgree) {
    auto reference = ngspice_measures(tran_netlist);
    if (!reference) GTEST_SKIP() << "ngspice is not installed";
    Measured ours = measure(tran_netlist);
    auto near = [&](const std::string& name, double relative) {
        ASSERT_TRUE(reference->values.count(name)) << name << " missing from ngspice's output:\n" << reference->log;
        const double theirs = reference->values.at(name);
        EXPECT_NEAR(ours.at(name), theirs, relative * std::abs(theirs)) << name;
    };
    // Crossing times: both interpolate linearly between points <= 10 us apart (h^2/(8 tau) = 1.25e-8 s).
    near("t50", 5e-5);
    near("trise", 5e-5);
    near("sr2", 5e-5);
    near("sfl", 5e-5);
    near("vat", 1e-5);
    near("q", 1e-4);
    near("srms", 1e-4);
    // ngspice's PP and AVG take its own points only (it may step past a peak or past TO).
    near("spp", 1e-4);
    near("savg", 1e-3);
    // Both fail to find a crossing that does not exist.
    EXPECT_EQ(reference->values.count("never"), 0u);
    EXPECT_NE(reference->log.find("failed"), std::string::npos) << reference->log;
    EXPECT_TRUE(std::isnan(ours.at("never")));
}

const char* const formula_netlist = R"(Measurements of measurements, and par()
.param gain=3
V1 in 0 1
R1 in out 1k
C1 out 0 1u IC=0
.tran 10u 5m 0 10u UIC
.options reltol=1e-6
.meas tran t10 WHEN v(out)=0.1
.meas tran t90 WHEN v(out)=0.9
.meas tran rise PARAM='t90 - t10'
.meas tran scaled MAX par('gain*v(out)')
.meas tran ratio PARAM='scaled/gain'
.meas tran never WHEN v(out)=2
.meas tran follows PARAM='never*2'
.meas tran half WHEN par('v(in)-v(out)')=0.5
.meas tran at_half FIND v(out) WHEN par('gain*(v(in)-v(out))')=1.5
.end
)";

TEST(NgspiceMeasure, ParamFormulasAndParExpressionsAgree) {
    auto reference = ngspice_measures(formula_netlist);
    if (!reference) GTEST_SKIP() << "ngspice is not installed";
    Measured ours = measure(formula_netlist);
    auto near = [&](const std::string& name, double relative) {
        ASSERT_TRUE(reference->values.count(name)) << name << " missing from ngspice's output:\n" << reference->log;
        const double theirs = reference->values.at(name);
        EXPECT_NEAR(ours.at(name), theirs, relative * std::abs(theirs)) << name;
    };
    near("rise", 1e-4);
    near("scaled", 1e-4);
    near("ratio", 1e-4);
    // par('expression') as the signal of a WHEN condition: v(out) = 1/2 at tau ln 2.
    near("half", 1e-4);
    near("at_half", 1e-4);
    EXPECT_NEAR(ours.at("half"), 1e-3 * std::log(2.0), 1e-4 * 1e-3 * std::log(2.0));
    EXPECT_NEAR(ours.at("at_half"), 0.5, 1e-4);
    // The 10-90 % rise of an RC is tau ln 9 exactly.
    EXPECT_NEAR(ours.at("rise"), 1e-3 * std::log(9.0), 1e-4 * 1e-3 * std::log(9.0));
    // A formula of a failed measurement fails, in both.
    EXPECT_EQ(reference->values.count("follows"), 0u);
    EXPECT_TRUE(std::isnan(ours.at("follows")));
}

// A name measured twice: ngspice measures and prints both, and a formula
// after the second reads the second.
const char* const redefined_netlist = R"(A measurement name defined twice
V1 in 0 SIN(0.25 1 1k)
R1 in 0 1k
.tran 10u 2m 0 10u
.meas tran x MAX v(in)
.meas tran x MIN v(in)
.meas tran y PARAM='x*2'
.end
)";

TEST(NgspiceMeasure, RedefinedName_FormulasReadTheLastDefinition) {
    auto reference = ngspice_measures(redefined_netlist);
    if (!reference) GTEST_SKIP() << "ngspice is not installed";
    Measured ours = measure(redefined_netlist);
    ASSERT_TRUE(reference->values.count("y")) << reference->log;
    EXPECT_NEAR(ours.at("y"), reference->values.at("y"), 1e-3);
    EXPECT_NEAR(ours.at("y"), 2 * (0.25 - 1.0), 1e-6);  // twice the sine's minimum
}

const char* const ac_netlist = R"(RC low-pass sweep
V1 in 0 AC 1
R1 in out 1k
C1 out 0 1u
.ac dec 50 1 100k
.save all
.meas ac f3db WHEN vdb(out)=-3
.meas ac dbat FIND vdb(out) AT=1k
.meas ac peak MAX vm(out)
.meas ac ph MIN vp(out)
.end
)";

TEST(NgspiceMeasure, AcMinusThreeDecibelsValuesAndExtremesAgree) {
    auto reference = ngspice_measures(ac_netlist);
    if (!reference) GTEST_SKIP() << "ngspice is not installed";
    Measured ours = measure(ac_netlist);
    // The same frequencies and the same linear interpolation: equal to ngspice's printed digits.
    for (const char* name : {"f3db", "dbat", "peak", "ph"}) {
        ASSERT_TRUE(reference->values.count(name)) << name << " missing from ngspice's output:\n" << reference->log;
        const double theirs = reference->values.at(name);
        EXPECT_NEAR(ours.at(name), theirs, 1e-5 * std::abs(theirs)) << name;
    }
}

}  // namespace
}  // namespace gravelsim
