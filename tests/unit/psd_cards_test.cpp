// .psd, .print psd and .meas psd: what they accept and where their errors point.
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/diag/source_manager.hpp"
#include "support/simulate.hpp"

namespace gravelsim {
namespace {

using test_support::elaborate_text;
using test_support::Elaborated;

// The error `message` at test.cir:line:col.
::testing::AssertionResult error_at(const Elaborated& e, std::string_view message, std::uint32_t line,
                                    std::uint32_t col) {
    for (const auto& d : e.diags.entries())
        if (d.severity == Severity::error && d.message == message && d.loc.line == line && d.loc.col == col)
            return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "no error '" << message << "' at " << line << ":" << col << "; got:\n"
                                         << e.messages();
}

// A quarter car on `road` (line 2 defines it), its source on line 8.
std::string car(const std::string& road, const std::string& tail) {
    return "car\n" + road +
           "\n"
           "mass mb body m=400\n"
           "spring ks body wheel k=20000\n"
           "damper cs body wheel b=1500\n"
           "mass mw wheel m=40\n"
           "spring kt wheel road k=200000\n"
           "displacement y road 0 road=r speed=20\n" +
           tail + ".end\n";
}

TEST(PsdCards, QuarterCarOnIsoRoad_ElaboratesWithoutError) {
    auto e = elaborate_text(car(".road r iso8608 class=C", ".psd dec 10 0.1 100\n.print psd a(body) x(body,wheel) "
                                                          "i(kt) v(wheel)\n.meas psd awk RMS a(body) WEIGHTING=wk "
                                                          "FROM=0.5 TO=80\n"));
    EXPECT_EQ(e->diags.error_count(), 0u) << e->messages();
    ASSERT_TRUE(e->circuit->analysis.psd);
    EXPECT_EQ(e->circuit->psd_outputs.size(), 4u);
    ASSERT_EQ(e->circuit->psd_measurements.size(), 1u);
    EXPECT_EQ(e->circuit->psd_outputs[1].header, "x(body,wheel)");
}

TEST(PsdCards, NoRoadDrivenSource_ErrorAtPsdCard) {
    auto e = elaborate_text("t\nmass m n m=1\nspring k n 0 k=1\nforce f n 0 1\n.psd dec 10 1 10\n.end\n");
    EXPECT_TRUE(error_at(*e, ".psd needs a random input: a displacement or roadforce card with road= an iso8608 road",
                         5, 1));
}

TEST(PsdCards, SineRoad_ErrorAtTheSource) {
    auto e = elaborate_text(car(".road r sine amplitude=0.01 wavelength=2", ".psd dec 10 1 10\n"));
    EXPECT_TRUE(error_at(*e, "'y' samples road 'r', which is no iso8608 road: .psd takes only roads with an ISO 8608 "
                             "spectrum as random inputs",
                         8, 1));
}

TEST(PsdCards, TwoSpeedsOnOneRoad_ErrorAtTheSecondSource) {
    std::string text = car(".road r iso8608 class=C", "displacement y2 road2 0 road=r speed=10\nspring k2 wheel road2 "
                                                      "k=1000\n.psd dec 10 1 10\n");
    auto e = elaborate_text(text);
    EXPECT_TRUE(error_at(*e, "'y2' drives over road 'r' at 10 m/s, 'y' at 20 m/s: .psd needs one speed per road (a "
                             "stationary input)",
                         9, 1));
}

TEST(PsdCards, BadGrid_ErrorsAtTheItem) {
    auto e = elaborate_text(car(".road r iso8608 class=C", ".psd dek 10 1 10\n"));
    EXPECT_TRUE(error_at(*e, "unknown PSD sweep 'dek' (did you mean 'dec'?); expected .psd dec|oct|lin N FSTART FSTOP",
                         9, 6));
    auto f = elaborate_text(car(".road r iso8608 class=C", ".psd dec 10 10 1\n"));
    EXPECT_TRUE(error_at(*f, "PSD frequencies need 0 < FSTART <= FSTOP", 9, 13));
}

TEST(PsdCards, UnknownWeightingProbeAndOption_ErrorsAtEach) {
    auto e = elaborate_text(car(".road r iso8608 class=C", ".psd dec 10 1 10\n"
                                                          ".meas psd a RMS a(body) WEIGHTING=wq\n"
                                                          ".meas psd b RMS q(body)\n"
                                                          ".meas psd c RMS a(body) TD=1\n"
                                                          ".meas psd d MAX a(body)\n"));
    EXPECT_TRUE(error_at(*e, "unknown weighting 'wq' (did you mean 'wk'?)", 10, 35));
    EXPECT_TRUE(error_at(*e, "unknown probe 'q()' of .psd (did you mean 'v'?); the probes are v() x() a() i()", 11, 17));
    EXPECT_TRUE(error_at(*e, "'.meas psd c' takes WEIGHTING=, FROM= and TO=, not 'TD' (did you mean 'to'?)", 12, 25));
    EXPECT_TRUE(error_at(*e, "'.meas psd' measures RMS, not 'MAX'; expected .meas psd NAME RMS PROBE "
                             "[WEIGHTING=wk|wd|we|wc|wf] [FROM=f1] [TO=f2]",
                         13, 13));
}

TEST(PsdCards, Expressions_NamedColumnsAndNonlinearTermsRefusedWhereWritten) {
    auto e = elaborate_text(car(".road r iso8608 class=C", ".psd dec 10 1 10\n"
                                                          ".print psd {x(body)-x(wheel)} f={2e5*x(wheel,road)}\n"
                                                          ".print psd {x(body)*x(wheel)} {x(body)+0.1} {3}\n"));
    ASSERT_EQ(e->circuit->psd_outputs.size(), 2u) << e->messages();
    EXPECT_EQ(e->circuit->psd_outputs[0].header, "x(body)-x(wheel)");
    EXPECT_EQ(e->circuit->psd_outputs[1].header, "f");
    EXPECT_TRUE(error_at(*e, "{x(body)*x(wheel)} is not a linear combination of its probes; .psd is a linear "
                             "analysis, so its expressions may only add probes times constants",
                         11, 13));
    EXPECT_TRUE(error_at(*e, "{x(body)+0.1} adds the constant 0.1; a PSD is of the random part of a signal, so leave "
                             "the constant out",
                         11, 32));
    EXPECT_TRUE(error_at(*e, "{3} reads no probe; a PSD is of v(), x(), a() or i() or a linear combination of them",
                         11, 46));
}

TEST(PsdCards, ClassAsNumber_StepsTheRoadClass) {
    auto e = elaborate_text(car(".road r iso8608 class={4}", ".psd dec 10 1 10\n"));
    EXPECT_EQ(e->diags.error_count(), 0u) << e->messages();
    EXPECT_DOUBLE_EQ(e->circuit->road_spectra.at("r").gd0, 1024e-6);  // class D
    auto f = elaborate_text(car(".road r iso8608 class={9}", ".psd dec 10 1 10\n"));
    EXPECT_TRUE(error_at(*f, "an ISO 8608 class given as a number is 1 (A) to 8 (H), not 9", 2, 24));
}

}  // namespace
}  // namespace gravelsim
