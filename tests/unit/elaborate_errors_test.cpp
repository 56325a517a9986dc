// Every error path of the elaborator, the element builders and the topology
// check: the message text and where it points (file:line:col).
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "gravelsim/diag/diagnostics.hpp"
#include "gravelsim/diag/source_manager.hpp"
#include "gravelsim/elaborate/elaborator.hpp"
#include "gravelsim/netlist/parser.hpp"
#include "support/diagnostic_match.hpp"
#include "support/simulate.hpp"
#include "gravelsim/analysis/operating_point.hpp"
#include "gravelsim/mna/mna_system.hpp"

namespace gravelsim {
namespace {

using test_support::elaborate_text;
using test_support::Elaborated;
using test_support::error_at;
using test_support::Match;
using test_support::reported;
using test_support::warning_at;

::testing::AssertionResult note_at(const Elaborated& e, std::string_view message, std::uint32_t line,
                                   std::uint32_t col) {
    return reported(e, Severity::note, message, line, col);
}

// A note must follow the diagnostic it belongs to.
bool note_follows(const Elaborated& e, std::string_view error, std::string_view note) {
    const auto& entries = e.diags.entries();
    for (std::size_t i = 0; i + 1 < entries.size(); ++i) {
        if (entries[i].message == error) return entries[i + 1].severity == Severity::note && entries[i + 1].message == note;
    }
    return false;
}

// ---------------------------------------------------------------- elements

TEST(ElementErrors, UnknownElementLetter_NamesLetterAndCard) {
    auto e = elaborate_text("t\nQ1 a b c model\nR1 a 0 1\n.tran 1u 1m\n");
    EXPECT_TRUE(reported(*e, Severity::error,
                         "unknown element type 'Q' of 'Q1'; gravelsim knows R C L K V I E F G H B D S W and X (subcircuits)", 2,
                         1, "test.cir", Match::prefix));
    EXPECT_EQ(e->diags.error_count(), 1u) << e->messages();
}

TEST(ElementErrors, KeywordWithoutInstanceName_ShowsUsage) {
    auto e = elaborate_text("t\nmass\n.tran 1u 1m\n");
    EXPECT_TRUE(reported(*e, Severity::error, "'mass' needs an instance name: ", 2, 1, "test.cir", Match::prefix));
}

TEST(ElementErrors, DuplicateName_ErrorAtSecondWithNoteAtFirst) {
    auto e = elaborate_text("t\nR1 a 0 1k\nC1 a 0 1u\n  r1 a 0 2k\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "duplicate element name 'r1'", 4, 3));
    EXPECT_TRUE(note_at(*e, "first defined here", 2, 1));
    EXPECT_TRUE(note_follows(*e, "duplicate element name 'r1'", "first defined here"));
}

TEST(ElementErrors, DuplicateNameInsideSubcircuit_UsesFlattenedName) {
    auto e = elaborate_text("t\n.subckt s a\nR1 a 0 1\nR1 a 0 2\n.ends\nX1 n s\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "duplicate element name 'x1.r1'", 4, 1));
    EXPECT_TRUE(note_at(*e, "first defined here", 3, 1));
}

TEST(ElementErrors, MissingNodes_NameTheMissingTerminal) {
    auto e = elaborate_text(
        "t\n"
        "R1 a\n"
        "V1 a\n"
        "E1 a 0 c\n"
        "G1 a 0\n"
        "F1 a 0\n"
        ".tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "R1: missing negative node", 2, 1));
    EXPECT_TRUE(error_at(*e, "V1: missing negative node", 3, 1));
    EXPECT_TRUE(error_at(*e, "E1: missing negative controlling node", 4, 1));
    EXPECT_TRUE(error_at(*e, "G1: missing positive controlling node", 5, 1));
    EXPECT_TRUE(error_at(*e, "F1: missing controlling source name", 6, 1));
}

TEST(ElementErrors, MissingValues_NameTheQuantity) {
    auto e = elaborate_text(
        "t\n"
        "R1 a 0\n"
        "C1 a 0\n"
        "L1 a 0\n"
        "E1 a 0 c 0\n"
        "G1 a 0 c 0\n"
        "F1 a 0 V9\n"
        "H1 a 0 V9\n"
        ".tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "R1: missing resistance", 2, 1));
    EXPECT_TRUE(error_at(*e, "C1: missing capacitance", 3, 1));
    EXPECT_TRUE(error_at(*e, "L1: missing inductance", 4, 1));
    EXPECT_TRUE(error_at(*e, "E1: missing voltage gain", 5, 1));
    EXPECT_TRUE(error_at(*e, "G1: missing transconductance", 6, 1));
    EXPECT_TRUE(error_at(*e, "F1: missing current gain", 7, 1));
    EXPECT_TRUE(error_at(*e, "H1: missing transresistance", 8, 1));
}

// ngspice 39 takes a bare DC as DC 0 and a bare AC as AC 1 (tests/netlists/golden/dialect_ac_magnitude.cir).
TEST(ElementErrors, BareDcAndAc_AreNgspicesZeroAndOne) {
    auto e = elaborate_text("t\nV1 a 0 DC\nR1 a 0 1\nI1 a 0 AC\n.tran 1u 1m\n");
    EXPECT_EQ(e->diags.error_count(), 0u) << e->messages();
}

TEST(ElementErrors, ZeroCapacitanceInductance_AreRejected_ZeroResistanceIsNgspicesMilliohm) {
    auto e = elaborate_text("t\nR1 a 0 0\nC1 a 0 {0}\nL1 a 0 0m\nR2 a 0 1\n.tran 1u 1m\n");
    EXPECT_TRUE(warning_at(*e, "r1: a zero resistance is taken as 1 mOhm, as ngspice 39 does (a 0 V source is an "
                               "ideal short)",
                           2, 1));
    EXPECT_TRUE(error_at(*e, "c1: capacitance must not be zero", 3, 1));
    EXPECT_TRUE(error_at(*e, "l1: inductance must not be zero", 4, 1));
    EXPECT_EQ(e->diags.error_count(), 2u) << e->messages();
}

TEST(ElementErrors, ZeroValueFromInstanceParameter_NamesTheInstancePath) {
    // Only the second instance is wrong; the message must say which one.
    auto e = elaborate_text(
        "t\n"
        ".subckt mass a params: c=1\n"
        "C1 a 0 {c}\n"
        ".ends\n"
        "X1 n1 mass\n"
        "X2 n2 mass c=0\n"
        ".tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "x2.c1: capacitance must not be zero", 3, 1));
    EXPECT_EQ(e->diags.error_count(), 1u) << e->messages();
}

TEST(ElementErrors, ExpressionWhereNodeExpected_PointsInsideTheBraces) {
    auto e = elaborate_text("t\nR1 {a} 0 1k\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "R1: expected a node name for the positive node, found an expression", 2, 5));
}

TEST(ElementErrors, CallWhereValueExpected_PointsAtTheCall) {
    auto e = elaborate_text("t\nR1 a 0 f(2)\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "R1: expected resistance here, found 'f(...)'", 2, 8));
}

TEST(ElementErrors, LeftoverItemsAndParameters_AreReportedEach) {
    auto e = elaborate_text("t\nR1 a 0 1k 2k\nR2 a 0 1k tc=2\nC1 a 0 1u ic=0 foo=1\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "r1: unexpected item '2k'", 2, 11));
    EXPECT_TRUE(error_at(*e, "r2: unexpected parameter 'tc' (did you mean 'tc1'?)", 3, 11));
    EXPECT_TRUE(error_at(*e, "c1: unexpected parameter 'foo'", 4, 16));
    EXPECT_EQ(e->diags.error_count(), 3u) << e->messages();
}

TEST(ElementErrors, UnknownParameterInValue_SuggestsTheClosest) {
    auto e = elaborate_text("t\n.param rload=1k\nR1 a 0 {2*rlod}\nR2 a 0 {2*rlaod}\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "unknown parameter 'rlod' (did you mean 'rload'?)", 3, 11));
    // Two neighbouring letters swapped are one edit, the commonest typo.
    EXPECT_TRUE(error_at(*e, "unknown parameter 'rlaod' (did you mean 'rload'?)", 4, 11));
    auto far = elaborate_text("t\n.param rload=1k\nR1 a 0 {2*rladox}\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*far, "unknown parameter 'rladox'", 3, 11));
}

// -------------------------------------------------------- controlled sources

TEST(ControlledSourceErrors, UnknownControllingSource_SuggestsTheClosest) {
    auto e = elaborate_text(
        "t\n"
        "V1 a 0 1\n"
        "Vsense a b 0\n"
        "R1 b 0 1k\n"
        "F1 0 c Vsens 2\n"
        "R2 c 0 1k\n"
        "H1 d 0 Vnone 2\n"
        "R3 d 0 1k\n"
        ".tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "f1: unknown controlling source 'vsens' (did you mean 'vsense'?)", 5, 8));
    EXPECT_TRUE(error_at(*e, "h1: unknown controlling source 'vnone'", 7, 8));
}

TEST(ControlledSourceErrors, ControllerWithoutBranchCurrent_IsNamedWithItsKind) {
    auto e = elaborate_text("t\nV1 a 0 1\nR1 a 0 1k\nF1 0 c R1 2\nR2 c 0 1k\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e,
                         "f1: 'r1' is a resistor, which has no branch current; the controlling element must be a V "
                         "source (or L, E, H)",
                         4, 8));
}

TEST(ControlledSourceErrors, ControllerInsideSubcircuit_IsLookedUpInTheInstance) {
    // As in ngspice, a controlling source named inside a subcircuit is that
    // instance's own element.
    auto e = elaborate_text(
        "t\n"
        "V1 a 0 1\n"
        ".subckt s p\n"
        "F1 0 p V1 2\n"
        "R1 p 0 1k\n"
        ".ends\n"
        "X1 n s\n"
        ".tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "x1.f1: unknown controlling source 'x1.v1'", 4, 8));
}

// ---------------------------------------------------------- source functions

TEST(SourceFunctionErrors, UnknownFunction_SuggestsTheClosest) {
    auto e = elaborate_text("t\nV1 a 0 SINX(0 1 50)\nR1 a 0 1\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "v1: unknown source function 'SINX' (did you mean 'sin'?)", 2, 8));
}

TEST(SourceFunctionErrors, ArgumentCountsAndValues_AreChecked) {
    auto e = elaborate_text(
        "t\n"
        "V1 a 0 SIN(0)\n"
        "V2 b 0 SIN(0 1 1 2 3 4 5)\n"
        "I1 c 0 PULSE(0 1 0 -1u)\n"
        "V3 d 0 PWL(0 0 1m)\n"
        "V4 e 0 PWL(0 0 2m 1 1m 0)\n"
        "V5 f 0 PULSE(1)\n"
        "V6 g 0 PWL()\n"
        ".tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "v1: SIN needs at least 2 values (VO VA FREQ TD THETA PHASE), got 1", 2, 8));
    EXPECT_TRUE(error_at(*e, "v2: SIN takes at most 6 values (VO VA FREQ TD THETA PHASE), got 7", 3, 8));
    EXPECT_TRUE(error_at(*e, "i1: PULSE TR must not be negative, got -1e-06", 4, 8));
    EXPECT_TRUE(error_at(*e, "v3: PWL needs pairs of values, got 3", 5, 8));
    EXPECT_TRUE(error_at(*e, "v4: PWL times must not decrease: t3=0.001 < t2=0.002", 6, 8));
    EXPECT_TRUE(error_at(*e, "v5: PULSE needs at least 2 values (V1 V2 TD TR TF PW PER NP), got 1", 7, 8));
    EXPECT_TRUE(error_at(*e, "v6: PWL needs at least one time-value pair", 8, 8));
}

TEST(SourceFunctionErrors, BadArgumentFromInstanceParameter_NamesTheInstancePath) {
    auto e = elaborate_text(
        "t\n"
        ".subckt src a params: tr=1u\n"
        "V1 a 0 PULSE(0 1 0 {tr})\n"
        "R1 a 0 1\n"
        ".ends\n"
        "X1 n1 src\n"
        "X2 n2 src tr=-1u\n"
        ".tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "x2.v1: PULSE TR must not be negative, got -1e-06", 3, 8));
    EXPECT_EQ(e->diags.error_count(), 1u) << e->messages();
}

TEST(SourceFunctionErrors, SecondTransientFunction_IsRejected) {
    auto e = elaborate_text("t\nV1 a 0 SIN(0 1 50) PULSE(0 1)\nR1 a 0 1\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "v1: a second transient function; only one is allowed", 2, 20));
}

TEST(SourceFunctionErrors, UnknownParameterInArgument_PointsAtIt) {
    auto e = elaborate_text("t\n.param amp=1\nV1 a 0 SIN(0 {ampl} 50)\nR1 a 0 1\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "unknown parameter 'ampl' (did you mean 'amp'?)", 3, 15));
}

TEST(SourceFunctionErrors, ValueAfterTheDcValue_IsALeftover) {
    auto e = elaborate_text("t\nV1 a 0 1 2\nR1 a 0 1\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "v1: unexpected item '2'", 2, 10));
}

// ---------------------------------------------------------------- .param

TEST(ParamErrors, BareNameOnParamCard_IsNotAnAssignment) {
    auto e = elaborate_text("t\n.param r\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "expected NAME=VALUE on a .param card", 2, 8));
}

TEST(ParamErrors, ReferenceBeforeDefinition_IsUnknown) {
    // Parameters are evaluated in order, so a later one is not yet visible.
    auto e = elaborate_text("t\n.param a={b*2} b=1\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "unknown parameter 'b'", 2, 11));
}

TEST(ParamErrors, CommandLineParamMatchingNothing_SuggestsTheClosest) {
    auto e = elaborate_text("t\n.param rload=1k\nR1 a 0 {rload}\n.tran 1u 1m\n", {"rlod=2k"});
    EXPECT_TRUE(reported(*e, Severity::error, "--param 'rlod' matches no top-level .param (did you mean 'rload'?)", 1,
                         1, "<command line>"));
}

TEST(ParamErrors, CommandLineParamNamingASubcircuitParameter_MatchesNothing) {
    auto e = elaborate_text("t\n.subckt s a params: r=1\nR1 a 0 {r}\n.ends\nX1 n s\n.tran 1u 1m\n", {"r=2"});
    EXPECT_TRUE(reported(*e, Severity::error, "--param 'r' matches no top-level .param", 1, 1, "<command line>"));
}

// ------------------------------------------------------------ subcircuits

constexpr const char* quarter_def =
    "t\n"
    ".subckt quarter road body params: ms=300 mu=40\n"
    "R1 road body {ms}\n"
    "R2 body 0 {mu}\n"
    ".ends quarter\n";

TEST(SubcircuitErrors, UnknownSubcircuit_SuggestsTheClosest) {
    auto e = elaborate_text(std::string(quarter_def) + "X1 road body quartr ms=350\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "unknown subcircuit 'quartr' (did you mean 'quarter'?)", 6, 14));
}

TEST(SubcircuitErrors, PinCountMismatch_NotesTheDefinition) {
    auto e = elaborate_text(std::string(quarter_def) + "X1 road quarter\nX2 a b c quarter\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "X1: subcircuit 'quarter' has 2 pins, but 1 node is given", 6, 1));
    EXPECT_TRUE(error_at(*e, "X2: subcircuit 'quarter' has 2 pins, but 3 nodes are given", 7, 1));
    EXPECT_TRUE(note_at(*e, "'quarter' is defined here", 2, 1));
    EXPECT_TRUE(note_follows(*e, "X1: subcircuit 'quarter' has 2 pins, but 1 node is given", "'quarter' is defined here"));
}

TEST(SubcircuitErrors, UnknownInstanceParameter_SuggestsTheClosest) {
    auto e = elaborate_text(std::string(quarter_def) + "X1 road body quarter ms=350 mss=1\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "X1: subcircuit 'quarter' has no parameter 'mss' (did you mean 'ms'?)", 6, 29));
    EXPECT_EQ(e->diags.error_count(), 1u) << e->messages();
}

TEST(SubcircuitErrors, MissingSubcircuitName_ShowsTheForm) {
    auto e = elaborate_text("t\nX1 ms=1\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "X1: missing subcircuit name (X name nodes... subckt [k=v ...])", 2, 1));
}

TEST(SubcircuitErrors, CallOrExpressionOnInstance_IsUnexpected) {
    auto e = elaborate_text(std::string(quarter_def) + "X1 road body quarter foo(1)\nX2 a b quarter {3}\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "X1: unexpected 'foo' on a subcircuit instance", 6, 22));
    EXPECT_TRUE(error_at(*e, "X2: unexpected '3' on a subcircuit instance", 7, 16));
}

TEST(SubcircuitErrors, DirectRecursion_NamesTheChain) {
    auto e = elaborate_text(
        "t\n"
        ".subckt loop a b\n"
        "R1 a b 1\n"
        "X1 a b loop\n"
        ".ends\n"
        "X1 n 0 loop\n"
        ".tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "recursive subcircuit: loop -> loop", 4, 1));
    EXPECT_EQ(e->diags.error_count(), 1u) << e->messages();
}

TEST(SubcircuitErrors, MutualRecursion_NamesTheChain) {
    auto e = elaborate_text(
        "t\n"
        ".subckt ping a\n"
        "X1 a pong\n"
        ".ends\n"
        ".subckt pong a\n"
        "X1 a ping\n"
        ".ends\n"
        "X1 n ping\n"
        ".tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "recursive subcircuit: ping -> pong -> ping", 6, 1));
}

TEST(SubcircuitErrors, AnalysisCardInsideSubcircuit_IsNotAllowed) {
    auto e = elaborate_text("t\n.subckt s a\nR1 a 0 1\n.tran 1u 1m\n.ends\nX1 n s\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "'.tran' is not allowed inside a subcircuit", 4, 1));
}

TEST(SubcircuitErrors, NestedDefinition_IsInvisibleOutsideItsParent) {
    auto e = elaborate_text(
        "t\n"
        ".subckt outer a\n"
        ".subckt inner a\n"
        "R1 a 0 1\n"
        ".ends\n"
        "X1 a inner\n"
        ".ends\n"
        "X1 n outer\n"
        "X2 m inner\n"
        ".tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "unknown subcircuit 'inner'", 9, 6));
    EXPECT_EQ(e->diags.error_count(), 1u) << e->messages();
}

TEST(SubcircuitErrors, FlattenedSizeLimit_StopsExpansion) {
    SourceManager sources;
    Diagnostics diags;
    auto parsed = netlist::parse_text("big.cir",
                                      "t\n"
                                      ".subckt four a\n"
                                      "R1 a 0 1\nR2 a 0 1\nR3 a 0 1\nR4 a 0 1\n"
                                      ".ends\n"
                                      "X1 n four\n"
                                      "X2 n four\n",
                                      sources, diags);
    ElaborationOptions options;
    options.max_elements = 6;
    elaborate(parsed, options, diags);
    ASSERT_EQ(diags.error_count(), 1u) << diags.render(sources);
    const auto& d = diags.entries().front();
    EXPECT_EQ(d.message,
              "the flattened netlist exceeds 6 elements (nested subcircuit instances multiply); stopping here");
    EXPECT_EQ(d.loc.line, 5u);
    EXPECT_EQ(d.loc.col, 1u);
}

// ------------------------------------------------------------------ .tran

TEST(TranErrors, NonPositiveTimes_PointAtTheValue) {
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran 0 1m\n"), "TSTEP must be positive", 2, 7));
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran -1u 1m\n"), "TSTEP must be positive", 2, 7));
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran 1u 0\n"), "TSTOP must be positive", 2, 10));
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran 1u 1m 0 0\n"), "TMAX must be positive", 2, 15));
}

TEST(TranErrors, TstartNotBeforeTstop_ShowsTheRange) {
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran 1u 1m 1m\n"), "TSTART must lie in [0, TSTOP) = [0, 0.001)", 2, 13));
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran 1u 1m 2m\n"), "TSTART must lie in [0, TSTOP) = [0, 0.001)", 2, 13));
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran 1u 1m -1u\n"), "TSTART must lie in [0, TSTOP) = [0, 0.001)", 2, 13));
}

TEST(TranErrors, TooManyOrTooFewValues) {
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran 1u 1m 0 1u 5\n"),
                         "too many values on .tran (expected .tran TSTEP TSTOP [TSTART [TMAX]] [UIC])", 2, 18));
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran 1u\n"),
                         ".tran needs TSTEP and TSTOP (.tran TSTEP TSTOP [TSTART [TMAX]] [UIC])", 2, 1));
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran\n"),
                         ".tran needs TSTEP and TSTOP (.tran TSTEP TSTOP [TSTART [TMAX]] [UIC])", 2, 1));
}

TEST(TranErrors, UnexpectedItem_ShowsTheForm) {
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran 1u 1m method=gear\n"),
                         "unexpected item on .tran (expected .tran TSTEP TSTOP [TSTART [TMAX]] [UIC])", 2, 13));
}

TEST(TranErrors, StepLongerThanSpan_IsRejected) {
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran 2m 1m\n"), "TSTEP 0.002 is longer than the simulated span 0.001", 2, 7));
    EXPECT_TRUE(error_at(*elaborate_text("t\n.tran 1m 2m 1.5m\n"),
                         "TSTEP 0.001 is longer than the simulated span 0.0005", 2, 7));
}

TEST(TranErrors, SecondTranCard_NotesTheFirst) {
    auto e = elaborate_text("t\n.tran 1u 1m\nR1 a 0 1\n.tran 2u 2m\n");
    EXPECT_TRUE(error_at(*e, "a second .tran card; only one transient analysis per netlist", 4, 1));
    EXPECT_TRUE(note_at(*e, "the first .tran is here", 2, 1));
}

TEST(TranErrors, UnknownParameterInTime_PointsAtIt) {
    auto e = elaborate_text("t\n.param ts=1u\n.tran {tss} 1m\n");
    EXPECT_TRUE(error_at(*e, "unknown parameter 'tss' (did you mean 'ts'?)", 3, 8));
}

// ---------------------------------------------------------------- .options

TEST(OptionErrors, UnknownOptions_AreWarnings) {
    auto e = elaborate_text("t\nR1 a 0 1\n.options method=gear noacct reltol=1e-4\n.tran 1u 1m\n");
    EXPECT_TRUE(warning_at(*e, "option 'method' is not used by gravelsim; ignored", 3, 10));
    EXPECT_TRUE(warning_at(*e, "option 'noacct' is not used by gravelsim; ignored", 3, 22));
    EXPECT_FALSE(e->diags.has_errors()) << e->messages();
    EXPECT_DOUBLE_EQ(e->circuit->analysis.options.reltol, 1e-4);
}

TEST(OptionErrors, BadSolverName_ListsTheChoices) {
    auto e = elaborate_text("t\nR1 a 0 1\n.options solver=lu\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "solver must be dense, klu or auto, not 'lu'", 3, 17));
}

TEST(OptionErrors, NonPositiveTolerances_AreRejected) {
    auto e = elaborate_text("t\nR1 a 0 1\n.options reltol=0 abstol=-1 maxsteps=0\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "option 'reltol' must be positive", 3, 17));
    EXPECT_TRUE(error_at(*e, "option 'abstol' must be positive", 3, 26));
    EXPECT_TRUE(error_at(*e, "option 'maxsteps' must be positive", 3, 38));
}

TEST(OptionErrors, ReltolOfOneOrMore_IsRejected) {
    auto e = elaborate_text("t\nR1 a 0 1\n.option reltol=1\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "reltol must be below 1", 3, 1));
}

// ------------------------------------------------------------------- .meas

TEST(MeasureWarnings, AMeasurementOfAnAnalysisNotRun_IsWarnedAtItsCard) {
    auto tran_only = elaborate_text("t\nV1 a 0 1 AC 1\nR1 a 0 1\n.tran 1u 1m\n.meas ac peak MAX vm(a)\n");
    EXPECT_TRUE(warning_at(*tran_only, "'.meas ac peak' is not measured: the netlist has no .ac card", 5, 1));
    EXPECT_FALSE(tran_only->diags.has_errors()) << tran_only->messages();
    auto ac_only = elaborate_text("t\nV1 a 0 1 AC 1\nR1 a 0 1\n.ac dec 10 1 1k\n.meas tran top MAX v(a)\n");
    EXPECT_TRUE(warning_at(*ac_only, "'.meas tran top' is not measured: the netlist has no .tran card", 5, 1));
    auto both = elaborate_text("t\nV1 a 0 1 AC 1\nR1 a 0 1\n.ac dec 10 1 1k\n.tran 1u 1m\n"
                               ".meas tran top MAX v(a)\n.meas ac peak MAX vm(a)\n");
    EXPECT_EQ(both->diags.warning_count(), 0u) << both->messages();
}

// The ISO 2631-1 total value and SEAT: every error at its item (col 1-based).
const char* const comfort_head = "t\nV1 a 0 SIN(0 1 5)\nR1 a 0 1\n.tran 1m 2\n";

TEST(MeasureTotalValueErrors, AnAxisTheStandardDoesNotRateAtThePoint_IsAnErrorAtItsKey) {
    auto e = elaborate_text(std::string(comfort_head) + ".meas tran b VTV x=v(a) rx=v(a) POINT=back\n");
    EXPECT_TRUE(error_at(*e, "ISO 2631-1 gives no weighting for axis rx at the back for comfort; it rates x, y, z there",
                         5, 25));
    EXPECT_EQ(e->diags.error_count(), 1u) << e->messages();
    auto h = elaborate_text(std::string(comfort_head) + ".meas tran h VTV ry=v(a) PURPOSE=health\n");
    EXPECT_TRUE(error_at(*h, "ISO 2631-1 gives no weighting for axis ry at the seat for health; it rates x, y, z there",
                         5, 18));
}

TEST(MeasureTotalValueErrors, UnknownKeysPointsAndPurposes_SuggestTheClosest) {
    auto key = elaborate_text(std::string(comfort_head) + ".meas tran v VTV x=v(a) zz=v(a)\n");
    EXPECT_TRUE(reported(*key, Severity::error, "'.meas v' takes x, y, z, rx, ry, rz, point, purpose, from, to, td "
                         "here, not 'zz'", 5, 25, "test.cir", Match::prefix));
    auto point = elaborate_text(std::string(comfort_head) + ".meas tran v VTV z=v(a) POINT=seet\n");
    EXPECT_TRUE(error_at(*point, "unknown point 'seet' (did you mean 'seat'?); one of seat, back, feet", 5, 31));
    auto purpose = elaborate_text(std::string(comfort_head) + ".meas tran v VTV z=v(a) purpose=heath\n");
    EXPECT_TRUE(error_at(*purpose, "unknown purpose 'heath' (did you mean 'health'?); one of comfort, health", 5, 33));
}

TEST(MeasureTotalValueErrors, NoAxisTwiceTheSameAxisAndAValueThatIsNoProbe_AreErrors) {
    auto none = elaborate_text(std::string(comfort_head) + ".meas tran v VTV POINT=seat\n");
    EXPECT_TRUE(reported(*none, Severity::error, "'.meas v': VTV needs at least one axis", 5, 14, "test.cir",
                         Match::prefix));
    auto twice = elaborate_text(std::string(comfort_head) + ".meas tran v VTV z=v(a) Z=v(a)\n");
    EXPECT_TRUE(error_at(*twice, "axis z is given twice in '.meas v'", 5, 25));
    auto number = elaborate_text(std::string(comfort_head) + ".meas tran v VTV z=3\n");
    EXPECT_TRUE(error_at(*number,
                         "z= needs the axis's acceleration: a probe such as a(seat) or a {expression}, not '3'", 5, 20));
    auto node = elaborate_text(std::string(comfort_head) + ".meas tran v VTV z=v(b)\n");
    EXPECT_TRUE(node->diags.has_errors()) << node->messages();
}

TEST(MeasureSeatErrors, ABaseSignalIsNeededAndAcIsRefused) {
    auto missing = elaborate_text(std::string(comfort_head) + ".meas tran s SEAT v(a)\n");
    EXPECT_TRUE(reported(*missing, Severity::error, "'.meas s': a signal is missing here", 5, 19, "test.cir",
                         Match::prefix));
    auto ac = elaborate_text("t\nV1 a 0 1 AC 1\nR1 a 0 1\n.ac dec 10 1 1k\n.meas ac s SEAT vm(a) vm(a)\n");
    EXPECT_TRUE(error_at(*ac, "'SEAT' measures a transient signal; use '.meas tran'", 5, 12));
    auto good = elaborate_text(std::string(comfort_head) + ".meas tran s SEAT v(a) {2*v(a)} WEIGHTING=wd\n"
                               ".meas tran t VTV x=v(a) y={v(a)/2} z=v(a) rz=v(a) point=SEAT purpose=comfort\n");
    EXPECT_FALSE(good->diags.has_errors()) << good->messages();
}

// --------------------------------------------------------------------- .ic

TEST(InitialConditionErrors, UnknownNode_SuggestsTheClosest) {
    auto e = elaborate_text("t\nV1 in 0 1\nR1 in n1 1k\nC1 n1 0 1u\n.ic v(n2)=1 v(foo)=2\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, ".ic names unknown node 'n2' (did you mean 'n1'?)", 5, 7));
    EXPECT_TRUE(error_at(*e, ".ic names unknown node 'foo'", 5, 15));
}

TEST(InitialConditionErrors, GroundNode_CannotBeSet) {
    auto e = elaborate_text("t\nR1 a 0 1\n.ic v(0)=1\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, ".ic cannot set the ground node", 3, 7));
}

TEST(InitialConditionErrors, NotAVoltageAssignment_ShowsTheForm) {
    auto e = elaborate_text("t\nR1 a 0 1\n.ic a=1 i(r1)=2 v(a,0)=1\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e, "expected v(node)=value on a .ic card", 3, 5));
    EXPECT_TRUE(error_at(*e, "expected v(node)=value on a .ic card", 3, 9));
    EXPECT_TRUE(error_at(*e, "expected v(node)=value on a .ic card", 3, 17));
}

// ------------------------------------------------------------------ .print

constexpr const char* print_base =
    "t\n"
    "V1 in 0 1\n"
    "R1 in out 1k\n"
    "C1 out 0 1u\n"
    ".tran 1u 1m\n";

TEST(PrintErrors, UnknownNode_SuggestsTheClosest) {
    auto e = elaborate_text(std::string(print_base) + ".print tran v(outt) v(in,ot)\n");
    EXPECT_TRUE(error_at(*e, "unknown node 'outt' (did you mean 'out'?)", 6, 15));
    EXPECT_TRUE(error_at(*e, "unknown node 'ot' (did you mean 'out'?)", 6, 26));
}

TEST(PrintErrors, UnknownElement_SuggestsTheClosest) {
    auto e = elaborate_text(std::string(print_base) + ".print tran i(r2) i(vv1)\n");
    EXPECT_TRUE(error_at(*e, "unknown element 'r2' in i() (did you mean 'r1'?)", 6, 15));
    EXPECT_TRUE(error_at(*e, "unknown element 'vv1' in i() (did you mean 'v1'?)", 6, 21));
}

TEST(PrintErrors, HierarchicalNamesAreFlattened) {
    auto e = elaborate_text(
        "t\n"
        ".subckt s a\n"
        "R1 a mid 1\n"
        "L1 mid 0 1m\n"
        ".ends\n"
        "V1 in 0 1\n"
        "X1 in s\n"
        ".tran 1u 1m\n"
        ".print tran v(x1.mid) i(x1.l1) v(x1.mdi) i(x1.l2)\n");
    EXPECT_TRUE(error_at(*e, "unknown node 'x1.mdi' (did you mean 'x1.mid'?)", 9, 34));
    EXPECT_TRUE(error_at(*e, "unknown element 'x1.l2' in i() (did you mean 'x1.l1'?)", 9, 44));
    EXPECT_EQ(e->diags.error_count(), 2u) << e->messages();
}

TEST(PrintErrors, WrongArgumentCounts) {
    auto e = elaborate_text(std::string(print_base) + ".print tran v(in,out,0) i(r1,c1) v()\n");
    EXPECT_TRUE(error_at(*e, "v() takes one node, or two for a difference: v(a) or v(a,b)", 6, 13));
    EXPECT_TRUE(reported(*e, Severity::error, "i() takes one element name: i(", 6, 25, "test.cir", Match::prefix));
    EXPECT_TRUE(error_at(*e, "v() takes one node, or two for a difference: v(a) or v(a,b)", 6, 34));
}

TEST(PrintErrors, UnknownProbeFunction_SuggestsTheClosest) {
    auto e = elaborate_text(std::string(print_base) + ".print tran vv(out)\n");
    EXPECT_TRUE(reported(*e, Severity::error, "unknown probe 'vv()' (did you mean 'v'?)", 6, 13, "test.cir",
                         Match::prefix));
}

TEST(PrintErrors, BareWord_IsNotAProbe) {
    auto e = elaborate_text(std::string(print_base) + ".print tran out\n");
    EXPECT_TRUE(reported(*e, Severity::error, "'out' is not a probe; write v(node), i(element)", 6, 13, "test.cir",
                         Match::prefix));
}

TEST(PrintErrors, UnknownNamesInsideNamedExpression_PointIntoTheExpression) {
    auto e = elaborate_text(std::string(print_base) + ".print tran p={v(ot)*2} q={i(r1)*gain}\n");
    EXPECT_TRUE(error_at(*e, "unknown node 'ot' (did you mean 'out'?)", 6, 18));
    EXPECT_TRUE(error_at(*e, "unknown parameter 'gain'", 6, 34));
}

TEST(PrintErrors, OtherAnalysesPrint_IsIgnoredWithAWarning) {
    auto e = elaborate_text(std::string(print_base) + ".print noise v(out)\n");
    EXPECT_TRUE(warning_at(*e, "only '.print tran ...', '.print dc ...', '.print ac ...' and '.print psd ...' are used by gravelsim; this .print is ignored",
                           6, 1));
    EXPECT_FALSE(e->diags.has_errors()) << e->messages();
}

// ------------------------------------------------------------ control cards

TEST(ControlCardErrors, UnknownCard_SuggestsTheClosest) {
    auto e = elaborate_text("t\nR1 a 0 1\n.trann 1u 1m\n.frobnicate\n");
    EXPECT_TRUE(error_at(*e, "unknown control card '.trann' (did you mean 'tran'?)", 3, 1));
    EXPECT_TRUE(error_at(*e, "unknown control card '.frobnicate'", 4, 1));
}

TEST(ControlCardErrors, IgnoredNgspiceCards_AreWarnings) {
    // Their contents are never read, so Xyce's nested braces on .four are no error either.
    auto e = elaborate_text("t\nR1 a 0 1\n.save v(a)\n.four 1k {{w(r1)}-1}\n.width out=80\n.tran 1u 1m\n");
    EXPECT_TRUE(warning_at(*e, "'.save' is not used by gravelsim; ignored", 3, 1));
    EXPECT_TRUE(warning_at(*e, "'.four' is not used by gravelsim; ignored", 4, 1));
    EXPECT_TRUE(warning_at(*e, "'.width' is not used by gravelsim; ignored", 5, 1));
    EXPECT_FALSE(e->diags.has_errors()) << e->messages();
}

TEST(ControlCardErrors, TempCard_TakesTheFirstTemperatureAndNeedsOne) {
    auto e = elaborate_text("t\nR1 a 0 1\n.temp 50 75\n.tran 1u 1m\n");
    EXPECT_TRUE(warning_at(*e, "gravelsim runs at the first temperature of .temp; the others are ignored", 3, 10));
    EXPECT_FALSE(e->diags.has_errors()) << e->messages();
    EXPECT_TRUE(error_at(*elaborate_text("t\nR1 a 0 1\n.temp\n.tran 1u 1m\n"),
                         "expected .temp T (the circuit temperature in C)", 3, 1));
}

// ------------------------------------------------------------------ topology

TEST(TopologyErrors, FloatingNode_IsNamed) {
    auto e = elaborate_text("t\nV1 a 0 1\nR1 a b 1k\nC1 b c 1u\nC2 c 0 1u\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e,
                         "node 'c' has no DC path to ground (only capacitors or current sources reach it); add a path "
                         "to ground or use '.tran ... uic' to skip the operating point",
                         4, 1));
    EXPECT_EQ(e->diags.error_count(), 1u) << e->messages();
}

TEST(TopologyErrors, FloatingGroup_NamesEveryNodeOnce) {
    auto e = elaborate_text("t\nI1 0 x 1m\nV1 a 0 1\nR1 a b 1k\nC1 b c 1u\nR2 c d 1k\nC2 d 0 1u\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e,
                         "nodes 'c', 'd' have no DC path to ground (only capacitors or current sources reach them); add "
                         "a path to ground or use '.tran ... uic' to skip the operating point",
                         5, 1));
    EXPECT_TRUE(error_at(*e,
                         "node 'x' has no DC path to ground (only capacitors or current sources reach it); add a path "
                         "to ground or use '.tran ... uic' to skip the operating point",
                         2, 1));
    EXPECT_EQ(e->diags.error_count(), 2u) << e->messages();
}

TEST(TopologyErrors, FloatingNodeUnderUic_IsAccepted) {
    auto e = elaborate_text("t\nV1 a 0 1\nR1 a b 1k\nC1 b c 1u\nC2 c 0 1u\n.tran 1u 1m uic\n");
    EXPECT_FALSE(e->diags.has_errors()) << e->messages();
}

TEST(TopologyErrors, LoopOfVoltageSources_NamesTheElements) {
    auto e = elaborate_text("t\nV1 a 0 1\nV2 a b 2\nR1 b 0 1\nE1 b 0 a 0 3\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e,
                         "e1 closes a loop of voltage sources: e1, v1, v2; the loop fixes no current, so the system is "
                         "singular",
                         5, 1));
}

TEST(TopologyErrors, ParallelVoltageSources_AreALoopEvenUnderUic) {
    auto e = elaborate_text("t\nV1 a 0 1\nV2 a 0 1\nR1 a 0 1\n.tran 1u 1m uic\n");
    EXPECT_TRUE(error_at(*e, "v2 closes a loop of voltage sources: v2, v1; the loop fixes no current, so the system is "
                             "singular",
                         3, 1));
}

TEST(TopologyErrors, VoltageSourceAndInductorLoop_IsSingularAtDc) {
    auto e = elaborate_text("t\nV1 a 0 1\nR1 a b 1\nL1 a c 1m\nL2 c 0 1m\n.tran 1u 1m\n");
    EXPECT_TRUE(error_at(*e,
                         "l2 closes a loop of voltage sources and inductors (at DC): l2, v1, l1; the loop fixes no "
                         "current, so the system is singular",
                         5, 1));
}

// Two springs side by side under a mass: a mechanical user hears about
// springs and the start that needs no operating point, not about inductors.
TEST(TopologyErrors, ParallelSprings_SaidAsStaticallyIndeterminate_WithTheUicRemedy) {
    auto e = elaborate_text("t\nmass m1 a m=10\nspring k1 a 0 k=100\nspring k2 a 0 k=200\nforce f1 a 0 f=1\n"
                            ".tran 1m 1\n");
    EXPECT_TRUE(error_at(*e,
                         "k2 closes a loop of springs and rigid links: k2, k1; at rest their forces are statically "
                         "indeterminate",
                         4, 1, Match::prefix));
    EXPECT_NE(e->messages().find("`uic` on .tran"), std::string::npos) << e->messages();
    auto under_uic = elaborate_text("t\nmass m1 a m=10\nspring k1 a 0 k=100\nspring k2 a 0 k=200\n"
                                    "force f1 a 0 f=1\n.tran 1m 1 uic\n");
    EXPECT_FALSE(under_uic->diags.has_errors()) << under_uic->messages();
}

TEST(TopologyErrors, VoltageSourceAndInductorLoopUnderUic_IsAccepted) {
    auto e = elaborate_text("t\nV1 a 0 1\nL1 a 0 1m\n.tran 1u 1m uic\n");
    EXPECT_FALSE(e->diags.has_errors()) << e->messages();
}

// ------------------------------------------------------------- all at once

TEST(Reporting, EveryProblemIsReportedInOnePass) {
    auto e = elaborate_text(
        "t\n"
        "C1 a 0 0\n"
        "Q1 a 0\n"
        "V1 a 0 SINE(1)\n"
        ".tran 0 1m\n"
        ".ic v(zz)=1\n"
        ".print tran v(zz)\n");
    EXPECT_EQ(e->diags.error_count(), 6u) << e->messages();
}

TEST(Reporting, RenderedMessage_HasFileLineColAndCaret) {
    auto e = elaborate_text(std::string(quarter_def) + "X1 road body quartr ms=350\n.tran 1u 1m\n");
    EXPECT_EQ(e->messages(),
              "test.cir:6:14: error: unknown subcircuit 'quartr' (did you mean 'quarter'?)\n"
              "    6 | X1 road body quartr ms=350\n"
              "      |              ^~~~~~\n");
}

}  // namespace
}  // namespace gravelsim

namespace gravelsim {
namespace {

TEST(PrintCard, XyceOutputOptions_AreWarnedAboutAndTheColumnsKept) {
    auto e = test_support::elaborate_text("t\nV1 1 0 1\nR1 1 0 1k\n.tran 1u 10u\n.print tran format=csv file=out.csv v(1)\n");
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    const char* tail = " is ignored: gravelsim writes CSV, to the file given with -o (or to standard output)";
    EXPECT_TRUE(warning_at(*e, std::string("Xyce's .print option format=csv") + tail, 5, 13));
    EXPECT_TRUE(warning_at(*e, std::string("Xyce's .print option file=out.csv") + tail, 5, 24));
    ASSERT_EQ(e->circuit->outputs.size(), 1u);
    EXPECT_EQ(e->circuit->outputs[0].header, "v(1)");
}

TEST(PrintCard, All_IsEveryNodeVoltageAndBranchCurrentThenTheNamedColumns) {
    auto e = test_support::elaborate_text("t\nV1 1 0 1\nR1 1 2 1k\nL1 2 0 1m\n.tran 1u 10u\n.print tran all v(1,2)\n");
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    std::vector<std::string> headers;
    for (const auto& c : e->circuit->outputs) headers.push_back(c.header);
    EXPECT_EQ(headers, (std::vector<std::string>{"v(1)", "v(2)", "i(v1)", "i(l1)", "v(1,2)"}));
}

// Xyce's spellings in .print: w() for p(), x1:r1 for the flattened x1.r1,
// device parameters (R1:R) skipped with a warning; a .print of another
// analysis is ignored with whatever it lists ({r1:r} is no syntax here).
TEST(PrintCard, XyceSpellings_AreReadOrSkippedWithAWarning) {
    auto e = test_support::elaborate_text(
        "t\n.subckt s a\nR1 a m 1k\nR2 m 0 1k\n.ends\nV1 1 0 1\nX1 1 s\n.tran 1u 10u\n"
        ".print tran w(v1) i(x1:r1) v(x1:m) R1:R\n.print noise v(1) {r1:r}\n");
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    std::vector<std::string> headers;
    for (const auto& c : e->circuit->outputs) headers.push_back(c.header);
    EXPECT_EQ(headers, (std::vector<std::string>{"w(v1)", "i(x1:r1)", "v(x1:m)"}));
    EXPECT_TRUE(warning_at(*e, "'R1:R' (Xyce's output of a device parameter) is not written by gravelsim; column skipped",
                           9, 36));
    EXPECT_TRUE(warning_at(*e, "only '.print tran ...', '.print dc ...', '.print ac ...' and '.print psd ...' are used by gravelsim; this .print is ignored",
                           10, 1));
}

TEST(PrintCard, XyceWildcards_ExpandToTheMatchingNodesAndElements) {
    auto e = test_support::elaborate_text(
        "t\nV1 in 0 AC 1\nR1 in b1 1k\nR2 b1 b2 1k\nC1 b2 0 1u\n.tran 1u 10u\n.ac dec 1 1 10\n"
        ".print tran v(b*) i(r?) v(zz*)\n.print ac vm(*) im(c*)\n");
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    std::vector<std::string> tran, ac;
    for (const auto& c : e->circuit->outputs) tran.push_back(c.header);
    for (const auto& c : e->circuit->ac_outputs) ac.push_back(c.header);
    EXPECT_EQ(tran, (std::vector<std::string>{"v(b1)", "v(b2)", "i(r1)", "i(r2)"}));
    EXPECT_EQ(ac, (std::vector<std::string>{"vm(in)", "vm(b1)", "vm(b2)", "im(c1)"}));
    EXPECT_TRUE(warning_at(*e, "v(zz*) matches nothing; no column written", 8, 25));
}

TEST(UserFunctions, ParamCardForm_DefinesAFunction) {
    auto e = test_support::elaborate_text("t\n.param dbl(x)={2*x} r0=3\nV1 1 0 {dbl(r0)}\nR1 1 0 1\n.op\n");
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    MnaSystem system(*e->circuit);
    const std::vector<double> x = solve_operating_point(system, {}, 0.0);
    EXPECT_DOUBLE_EQ(x[static_cast<std::size_t>(*e->circuit->find_node("1"))], 6.0);
}

TEST(UserFunctions, BothCardForms_AndSubcircuitScope_Evaluate) {
    auto e = test_support::elaborate_text(
        "t\n"
        ".func sq(x)={x*x}\n"
        ".func hyp(a, b) {sqrt(sq(a) + sq(b))}\n"
        ".subckt load n\n"
        ".func half(x) {x/2}\n"
        "R1 n 0 {half(hyp(3k, 4k))}\n"
        ".ends\n"
        "V1 1 0 {hyp(3, 4)}\n"
        "X1 1 load\n"
        ".op\n");
    ASSERT_FALSE(e->diags.has_errors()) << e->messages();
    MnaSystem system(*e->circuit);
    const std::vector<double> x = solve_operating_point(system, {}, 0.0);
    const auto node = static_cast<std::size_t>(*e->circuit->find_node("1"));
    EXPECT_DOUBLE_EQ(x[node], 5.0);
    // 5 V across half of 5 kohm.
    const Element* v1 = e->circuit->find_element("v1");
    ASSERT_NE(v1, nullptr);
    EXPECT_NEAR(x[static_cast<std::size_t>(*v1->branch())], -5.0 / 2500.0, 1e-15);
}

}  // namespace
}  // namespace gravelsim
