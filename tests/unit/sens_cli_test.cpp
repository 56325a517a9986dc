// `gravelsim sens` and `gravelsim optimize` run as the real executable:
// their tables, exit codes and messages.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "support/cli_runner.hpp"

namespace gravelsim {
namespace {

namespace fs = std::filesystem;
using test::fields_of;
using test::lines_of;
using test::read_file;

// v(out) of a divider charging C: v(1m) = vs (1 - exp(-1m / (r c))).
const char* rc_netlist = R"(RC
.param r=1k c=1u vs=2
V1 in 0 {vs}
R1 in out {r}
C1 out 0 {c}
.options reltol=1e-6
.tran 10u 2m uic
.print tran v(out)
.meas tran vend FIND v(out) AT=1m
.end
)";

class SensCliTest : public test::ScratchDirTest {};

TEST_F(SensCliTest, MeasurementTable_HasAColumnPerParameter) {
    const auto netlist = write("rc.cir", rc_netlist);
    const auto out = run({"sens", netlist.string(), "--wrt", "r,vs", "-o", (dir_ / "s.csv").string()});
    ASSERT_EQ(out.exit_code, 0) << out.err;
    const auto lines = lines_of(read_file(dir_ / "s.csv"));
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[0], "measurement,value,d/d(r),d/d(vs)");
    const auto f = fields_of(lines[1]);
    ASSERT_EQ(f.size(), 4u);
    EXPECT_EQ(f[0], "vend");
    const double e = std::exp(-1.0);
    EXPECT_NEAR(std::stod(f[1]), 2 * (1 - e), 1e-5);
    EXPECT_NEAR(std::stod(f[2]), -2 * 1e-3 / (1e6 * 1e-6) * e, 1e-8);  // -vs t / (r^2 c) exp(-t / (r c))
    EXPECT_NEAR(std::stod(f[3]), 1 - e, 1e-5);
}

TEST_F(SensCliTest, Waveforms_NameEachDerivativeColumn) {
    const auto netlist = write("rc.cir", rc_netlist);
    const auto out = run({"sens", netlist.string(), "--wrt", "c", "-o", "-", "--waveforms", (dir_ / "w.csv").string()});
    ASSERT_EQ(out.exit_code, 0) << out.err;
    const auto lines = lines_of(read_file(dir_ / "w.csv"));
    EXPECT_EQ(lines[0], "time,v(out),d(v(out))/d(c)");
    EXPECT_EQ(lines.size(), 202u);
}

TEST_F(SensCliTest, UnknownParameter_IsExitTwoWithTheList) {
    const auto netlist = write("rc.cir", rc_netlist);
    const auto out = run({"sens", netlist.string(), "--wrt", "rr", "-o", (dir_ / "s.csv").string()});
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_NE(out.err.find("'rr' is not a top-level .param of the netlist (its parameters: r, c, vs)"),
              std::string::npos)
        << out.err;
    EXPECT_FALSE(fs::exists(dir_ / "s.csv"));
}

TEST_F(SensCliTest, BadNetlist_IsExitTwoWithItsLocation) {
    const auto netlist = write("bad.cir", "bad\nR1 a 0 {1+}\n.tran 1m 1\n.end\n");
    const auto out = run({"sens", netlist.string(), "--wrt", "r"});
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_NE(out.err.find("bad.cir:2:"), std::string::npos) << out.err;
}

// q = (va - 1)^2 + 2 (vb + 1/2)^2 + va vb / 2 of two source currents into 1 ohm.
const char* quadratic = R"(quadratic
.param ia=0 ib=0
I1 0 a {ia}
R1 a 0 1
I2 0 b {ib}
R2 b 0 1
.tran 1m 2m
.meas tran va FIND v(a) AT=1m
.meas tran vb FIND v(b) AT=1m
.meas tran q PARAM='(va-1)**2 + 2*(vb+0.5)**2 + 0.5*va*vb'
.end
)";

TEST_F(SensCliTest, Optimize_WritesEveryEvaluationAndTheOptimumLast) {
    const auto netlist = write("q.cir", quadratic);
    const auto out = run({"optimize", netlist.string(), "--vary", "ia=-3:3", "--vary", "ib=-3:3", "--minimize", "q",
                          "--subject-to", "va<=1", "-o", (dir_ / "o.csv").string()});
    ASSERT_EQ(out.exit_code, 0) << out.err;
    EXPECT_NE(out.err.find("converged"), std::string::npos) << out.err;
    EXPECT_NE(out.err.find("active limits: va<=1"), std::string::npos) << out.err;
    const auto lines = lines_of(read_file(dir_ / "o.csv"));
    ASSERT_GE(lines.size(), 3u);
    EXPECT_EQ(lines[0], "iteration,ia,ib,va,vb,q");
    const auto last = fields_of(lines.back());
    EXPECT_NEAR(std::stod(last[1]), 1.0, 1e-5);
    EXPECT_NEAR(std::stod(last[2]), -0.625, 1e-4);
}

TEST_F(SensCliTest, Optimize_NotConverged_IsExitOneWithTheBestPoint) {
    const auto netlist = write("q.cir", quadratic);
    const auto out = run({"optimize", netlist.string(), "--vary", "ia=-3:3", "--vary", "ib=-3:3", "--minimize", "q",
                          "--max-evals", "2", "-o", (dir_ / "o.csv").string()});
    EXPECT_EQ(out.exit_code, 1) << out.err;
    EXPECT_NE(out.err.find("did not converge after 2 evaluations"), std::string::npos) << out.err;
    EXPECT_EQ(lines_of(read_file(dir_ / "o.csv")).size(), 4u);  // header, two evaluations, the best again
}

TEST_F(SensCliTest, Optimize_BadBounds_IsExitTwo) {
    const auto netlist = write("q.cir", quadratic);
    const auto out = run({"optimize", netlist.string(), "--vary", "ia=3:-3", "--minimize", "q"});
    EXPECT_EQ(out.exit_code, 2);
    EXPECT_NE(out.err.find("LO < HI"), std::string::npos) << out.err;
}

TEST_F(SensCliTest, Pareto_TradesOneMeasurementForTheOther) {
    const auto netlist = write("q.cir", quadratic);
    const auto out = run({"optimize", netlist.string(), "--vary", "ia=-3:3", "--vary", "ib=-3:3", "--pareto", "q,va",
                          "--points", "3", "-o", (dir_ / "p.csv").string()});
    ASSERT_EQ(out.exit_code, 0) << out.err;
    const auto lines = lines_of(read_file(dir_ / "p.csv"));
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(lines[0], "point,bound_va,ia,ib,va,vb,q,converged");
    // Along the front q rises as va is held lower.
    double previous = -1e300;
    for (std::size_t i = 1; i < lines.size(); ++i) {
        const auto f = fields_of(lines[i]);
        EXPECT_LE(std::stod(f[4]), std::stod(f[1]) + 1e-6) << lines[i];
        EXPECT_GE(std::stod(f[6]), previous - 1e-9) << lines[i];
        previous = std::stod(f[6]);
    }
}

}  // namespace
}  // namespace gravelsim
