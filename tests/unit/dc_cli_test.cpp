// The executable with .dc: BASE.dc.csv with the swept source first, then
// the .print dc columns (every node and branch without one), and .meas dc
// over the swept value in BASE.meas.csv, checked against the divider's
// closed form v(mid) = 3/4 V1; a descending sweep measures the same.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"

namespace gravelsim {
namespace {

using test::lines_of;
using test::numbers_of;
using test::Outcome;
using test::read_file;

class DcCli : public test::ScratchDirTest {
protected:
    std::string divider(const std::string& dc_card) const {
        return "divider\nV1 in 0 0\nR1 in mid 1k\nR2 mid 0 3k\n" + dc_card +
               "\n.print dc v(mid)\n.meas dc vmax MAX v(mid)\n.meas dc cross WHEN v(mid)=0.6\n"
               ".meas dc at FIND v(mid) AT=1.1\n.meas dc mean AVG v(mid) FROM=0 TO=2\n.op\n.end\n";
    }
    // name -> value of BASE.meas.csv
    double measured(const std::string& name) const {
        for (const auto& line : lines_of(read_file(dir_ / "base.meas.csv")))
            if (line.starts_with(name + ",")) return std::strtod(line.c_str() + name.size() + 1, nullptr);
        ADD_FAILURE() << "no measurement " << name;
        return 0;
    }
};

TEST_F(DcCli, SweepWithOp_WritesDcTableAndMeasurements) {
    const auto netlist = write("div.cir", divider(".dc V1 -2 2 0.25"));
    const Outcome o = run({"run", netlist.string(), "-o", (dir_ / "base").string()});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const auto rows = lines_of(read_file(dir_ / "base.dc.csv"));
    ASSERT_EQ(rows.size(), 18u);
    EXPECT_EQ(rows[0], "v1,v(mid)");
    for (std::size_t k = 1; k < rows.size(); ++k) {
        const auto r = numbers_of(rows[k]);
        ASSERT_EQ(r.size(), 2u) << rows[k];
        EXPECT_NEAR(r[0], -2.0 + 0.25 * static_cast<double>(k - 1), 1e-15);
        EXPECT_NEAR(r[1], 0.75 * r[0], 1e-12);
    }
    EXPECT_NEAR(measured("vmax"), 1.5, 1e-12);
    EXPECT_NEAR(measured("cross"), 0.8, 1e-12);
    EXPECT_NEAR(measured("at"), 0.825, 1e-12);
    // The mean of 3/4 V over V in [0, 2].
    EXPECT_NEAR(measured("mean"), 0.75, 1e-12);
}

TEST_F(DcCli, DescendingSweep_MeasuresOverTheSweptValue) {
    const auto netlist = write("div.cir", divider(".dc V1 2 -2 -0.25"));
    const Outcome o = run({"run", netlist.string(), "-o", (dir_ / "base").string()});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const auto rows = lines_of(read_file(dir_ / "base.dc.csv"));
    ASSERT_EQ(rows.size(), 18u);
    EXPECT_NEAR(numbers_of(rows[1])[0], 2.0, 1e-15);
    EXPECT_NEAR(measured("cross"), 0.8, 1e-12);
    EXPECT_NEAR(measured("at"), 0.825, 1e-12);
    EXPECT_NEAR(measured("mean"), 0.75, 1e-12);
}

TEST_F(DcCli, WithoutPrintDc_EveryNodeAndBranchIsWritten) {
    const auto netlist = write("div.cir", "divider\nV1 in 0 0\nR1 in mid 1k\nR2 mid 0 3k\n.dc V1 0 1 0.5\n.end\n");
    const Outcome o = run({"run", netlist.string()});
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const auto rows = lines_of(o.out);
    ASSERT_EQ(rows.size(), 4u) << o.out;
    EXPECT_EQ(rows[0], "v1,v(in),v(mid),i(v1)");
    const auto last = numbers_of(rows[3]);
    ASSERT_EQ(last.size(), 4u);
    EXPECT_NEAR(last[1], 1.0, 1e-15);
    EXPECT_NEAR(last[2], 0.75, 1e-12);
    EXPECT_NEAR(last[3], -1.0 / 4000.0, 1e-15);
}

}  // namespace
}  // namespace gravelsim
