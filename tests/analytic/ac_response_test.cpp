// .ac against transfer functions worked out by hand: an RC low-pass, a series
// RLC (capacitor voltage and loop current), the mobility of a half car (body
// on two springs and dampers, driven by a force) from (jw M + B + K/jw)^-1 F,
// and the displacement, velocity and acceleration transmissibility of a
// mass on a spring and damper over a moving base. Magnitudes to 1e-9
// relative, phases to 1e-7 rad; every ngspice probe (vm vp vdb vr vi im ip).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "gravelsim/analysis/ac.hpp"
#include "support/small_signal.hpp"

namespace gravelsim {
namespace {

using Complex = std::complex<double>;
using test_support::ac_table;
using test_support::Table;

constexpr double magnitude_tolerance = 1e-9;  // relative
constexpr double phase_tolerance = 1e-7;      // rad
constexpr double pi = std::numbers::pi;

// Checks every part of one complex probe against the expected phasor. The
// columns are named like ngspice's: vm(x), vp(x), vdb(x), vr(x), vi(x).
void expect_phasor(const Table& t, std::size_t row, const std::string& magnitude, const std::string& phase,
                   Complex expected) {
    const double f = t.rows[row][0];
    const double m = t.rows[row][t.column(magnitude)];
    EXPECT_NEAR(m, std::abs(expected), magnitude_tolerance * std::abs(expected)) << magnitude << " at " << f << " Hz";
    EXPECT_NEAR(t.rows[row][t.column(phase)], std::arg(expected), phase_tolerance) << phase << " at " << f << " Hz";
}

TEST(AcRc, LowPass_EveryVoltageProbeMatchesTransferFunction) {
    const double r = 1e3, c = 1e-6;
    Table t = ac_table("RC low-pass\n"
                       "V1 in 0 AC 1\n"
                       "R1 in out 1k\n"
                       "C1 out 0 1u\n"
                       ".ac dec 20 1 1meg\n"
                       ".print ac vm(out) vp(out) vdb(out) vr(out) vi(out) vm(in,out) vp(in,out)\n");
    ASSERT_EQ(t.rows.size(), 6u * 20u + 1u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double w = 2 * pi * t.rows[k][0];
        const Complex h = 1.0 / Complex(1.0, w * r * c);
        expect_phasor(t, k, "vm(out)", "vp(out)", h);
        expect_phasor(t, k, "vm(in,out)", "vp(in,out)", 1.0 - h);
        EXPECT_NEAR(t.rows[k][t.column("vdb(out)")], 20 * std::log10(std::abs(h)), 1e-9 * std::max(1.0, -20 * std::log10(std::abs(h))));
        EXPECT_NEAR(t.rows[k][t.column("vr(out)")], h.real(), magnitude_tolerance * std::abs(h));
        EXPECT_NEAR(t.rows[k][t.column("vi(out)")], h.imag(), magnitude_tolerance * std::abs(h));
    }
    // The corner: -3.0103 dB and -pi/4 at 1/(2 pi RC).
    Table corner = ac_table("RC corner\nV1 in 0 AC 1\nR1 in out 1k\nC1 out 0 1u\n"
                            ".ac lin 1 {1/(2*pi*1k*1u)} {1/(2*pi*1k*1u)}\n.print ac vdb(out) vp(out)\n");
    ASSERT_EQ(corner.rows.size(), 1u);
    EXPECT_NEAR(corner.rows[0][1], -10 * std::log10(2.0), 1e-9);
    EXPECT_NEAR(corner.rows[0][2], -pi / 4, phase_tolerance);
}

// ngspice's ac=: the resistor is 1 kohm for the operating point and 3 kohm
// in .ac, so the low-pass corner is at 1/(2 pi 3k C), and i(r1) in AC is
// its AC conductance times the voltage across it.
TEST(AcRc, ResistorAcValue_SetsTheSmallSignalResistanceAndCurrent) {
    const double r_ac = 3e3, c = 1e-6;
    Table t = ac_table("RC with an AC resistance\n"
                       "V1 in 0 DC 1 AC 1\n"
                       "R1 in out 1k ac=3k\n"
                       "C1 out 0 1u\n"
                       ".ac dec 10 1 1meg\n"
                       ".print ac vm(out) vp(out) im(r1) ip(r1)\n");
    ASSERT_EQ(t.rows.size(), 6u * 10u + 1u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double w = 2 * pi * t.rows[k][0];
        const Complex h = 1.0 / Complex(1.0, w * r_ac * c);
        expect_phasor(t, k, "vm(out)", "vp(out)", h);
        expect_phasor(t, k, "im(r1)", "ip(r1)", (1.0 - h) / r_ac);
    }
}

TEST(AcRc, SourceMagnitudeAndPhase_ScaleTheResponse) {
    // AC 2 30: a phasor 2 e^{j 30 deg}; the response scales with it.
    const double r = 1e3, c = 1e-6;
    Table t = ac_table("RC, AC 2 30\nV1 in 0 AC 2 30\nR1 in out 1k\nC1 out 0 1u\n.ac oct 4 10 1k\n"
                       ".print ac vm(out) vp(out) im(r1) ip(r1) im(v1) ip(v1)\n");
    const Complex source = std::polar(2.0, 30.0 * pi / 180.0);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double w = 2 * pi * t.rows[k][0];
        const Complex v_out = source / Complex(1.0, w * r * c);
        expect_phasor(t, k, "vm(out)", "vp(out)", v_out);
        const Complex i_r = (source - v_out) / r;
        expect_phasor(t, k, "im(r1)", "ip(r1)", i_r);
        // SPICE's direction: the source current flows from n+ through the source, so it is -i(r1).
        expect_phasor(t, k, "im(v1)", "ip(v1)", -i_r);
    }
}

TEST(AcRlc, SeriesRlc_CapacitorVoltageAndCurrentMatchClosedForm) {
    const double r = 10, l = 10e-3, c = 10e-6;
    Table t = ac_table("Series RLC\nV1 in 0 AC 1\nR1 in mid 10\nL1 mid out 10m\nC1 out 0 10u\n"
                       ".ac dec 50 10 100k\n"
                       ".print ac vm(out) vp(out) vdb(out) vr(out) vi(out) im(l1) ip(l1) ir(l1) ii(l1) idb(l1) "
                       "im(c1) ip(c1)\n");
    ASSERT_EQ(t.rows.size(), 4u * 50u + 1u);
    double peak_current = 0, peak_at = 0;
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double w = 2 * pi * t.rows[k][0];
        const Complex z = Complex(r, w * l - 1.0 / (w * c));
        const Complex i = 1.0 / z;
        const Complex vc = i / Complex(0.0, w * c);
        expect_phasor(t, k, "vm(out)", "vp(out)", vc);
        expect_phasor(t, k, "im(l1)", "ip(l1)", i);
        expect_phasor(t, k, "im(c1)", "ip(c1)", i);  // the loop current, from jwC v(out)
        EXPECT_NEAR(t.rows[k][t.column("vr(out)")], vc.real(), magnitude_tolerance * std::abs(vc));
        EXPECT_NEAR(t.rows[k][t.column("vi(out)")], vc.imag(), magnitude_tolerance * std::abs(vc));
        EXPECT_NEAR(t.rows[k][t.column("ir(l1)")], i.real(), magnitude_tolerance * std::abs(i));
        EXPECT_NEAR(t.rows[k][t.column("ii(l1)")], i.imag(), magnitude_tolerance * std::abs(i));
        EXPECT_NEAR(t.rows[k][t.column("idb(l1)")], 20 * std::log10(std::abs(i)), 1e-8);
        if (t.rows[k][t.column("im(l1)")] > peak_current) {
            peak_current = t.rows[k][t.column("im(l1)")];
            peak_at = t.rows[k][0];
        }
    }
    // Resonance at 1/(2 pi sqrt(LC)) = 503.3 Hz, where the current is 1/R:
    // the grid point nearest it carries the peak.
    const double f0 = 1 / (2 * pi * std::sqrt(l * c));
    EXPECT_LT(std::abs(std::log10(peak_at / f0)), 0.5 / 50) << peak_at;
    EXPECT_LE(peak_current, 1 / r * (1 + 1e-12));
}

// A capacitor written from ground to the node: its current, from n+ (ground)
// through it to n-, is -jwC v(out).
TEST(AcRc, CapacitorFromGround_CurrentIsMinusJwCV) {
    const double r = 1e3, c = 1e-6;
    Table t = ac_table("RC reversed\nV1 in 0 AC 1\nR1 in out 1k\nC1 0 out 1u\n.ac dec 10 10 100k\n"
                       ".print ac im(c1) ip(c1) ir(c1) ii(c1)\n");
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double w = 2 * pi * t.rows[k][0];
        const Complex v = 1.0 / Complex(1.0, w * r * c);
        const Complex i = -Complex(0.0, w * c) * v;
        expect_phasor(t, k, "im(c1)", "ip(c1)", i);
        EXPECT_NEAR(t.rows[k][t.column("ir(c1)")], i.real(), magnitude_tolerance * std::abs(i));
        EXPECT_NEAR(t.rows[k][t.column("ii(c1)")], i.imag(), magnitude_tolerance * std::abs(i));
    }
}

// The mass matrix of a rigid beam seen at its axles (m, af, ar, R^2), as in
// the study's bicycle model: kinetic energy in v_f and v_r.
Eigen::Matrix2d body_mass_matrix(double m, double af, double ar, double r2) {
    const double l = af + ar;
    Eigen::Matrix2d mass;
    mass << m * (ar * ar + r2) / (l * l), m * (af * ar - r2) / (l * l), m * (af * ar - r2) / (l * l),
        m * (af * af + r2) / (l * l);
    return mass;
}

TEST(AcMechanical, HalfCarMobility_MatchesMatrixSolution) {
    // The study's body (m = 1500 kg, af = ar = 2 m, R^2 = l^2/12) on springs
    // kf, kr with dampers bf, br, pushed at the front by a unit force. The
    // axle velocities solve (jw M + B + K/(jw)) V = F.
    const double m = 1500, af = 2, ar = 2, kf = 10000, kr = 15000, bf = 800, br = 900;
    const double l = af + ar;
    const Eigen::Matrix2d mass = body_mass_matrix(m, af, ar, l * l / 12);
    Table t = ac_table("half car mobility\n"
                       "body car front rear m=1500 af=2 ar=2 R={4/sqrt(12)}\n"
                       "spring sf front 0 k=10000\nspring sr rear 0 k=15000\n"
                       "damper bf front 0 b=800\ndamper br rear 0 b=900\n"
                       "force push front 0 AC 1\n"
                       ".ac dec 25 0.05 50\n"
                       ".print ac vm(front) vp(front) vr(front) vi(front) vdb(front) vm(rear) vp(rear)\n"
                       "+ xm(front) xp(front) xm(rear) xp(rear) am(rear) ap(rear) adb(rear) xdb(front)\n"
                       "+ im(sf) ip(sf) im(sr) ip(sr) im(bf) ip(bf) vm(front,rear) vp(front,rear)\n");
    ASSERT_EQ(t.rows.size(), 3u * 25u + 1u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double w = 2 * pi * t.rows[k][0];
        const Complex jw(0.0, w);
        Eigen::Matrix2cd a = jw * mass.cast<Complex>();
        a(0, 0) += bf + kf / jw;
        a(1, 1) += br + kr / jw;
        const Eigen::Vector2cd force(1.0, 0.0);
        const Eigen::Vector2cd v = a.partialPivLu().solve(force);
        expect_phasor(t, k, "vm(front)", "vp(front)", v[0]);
        expect_phasor(t, k, "vm(rear)", "vp(rear)", v[1]);
        expect_phasor(t, k, "xm(front)", "xp(front)", v[0] / jw);
        expect_phasor(t, k, "xm(rear)", "xp(rear)", v[1] / jw);
        expect_phasor(t, k, "am(rear)", "ap(rear)", v[1] * jw);
        expect_phasor(t, k, "vm(front,rear)", "vp(front,rear)", v[0] - v[1]);
        // Spring force k x, damper force b v, both tension-positive from the first node.
        expect_phasor(t, k, "im(sf)", "ip(sf)", kf * v[0] / jw);
        expect_phasor(t, k, "im(sr)", "ip(sr)", kr * v[1] / jw);
        expect_phasor(t, k, "im(bf)", "ip(bf)", bf * v[0]);
        EXPECT_NEAR(t.rows[k][t.column("vr(front)")], v[0].real(), magnitude_tolerance * std::abs(v[0]));
        EXPECT_NEAR(t.rows[k][t.column("vi(front)")], v[0].imag(), magnitude_tolerance * std::abs(v[0]));
        EXPECT_NEAR(t.rows[k][t.column("vdb(front)")], 20 * std::log10(std::abs(v[0])), 1e-8);
        EXPECT_NEAR(t.rows[k][t.column("adb(rear)")], 20 * std::log10(std::abs(v[1] * jw)), 1e-8);
        EXPECT_NEAR(t.rows[k][t.column("xdb(front)")], 20 * std::log10(std::abs(v[0] / jw)), 1e-8);
    }
}

TEST(AcMechanical, DecoupledBody_FrontForceDoesNotMoveRear) {
    // R^2 = af*ar: the axles are independent single masses m*ar/l and m*af/l.
    const double m = 1200, af = 1.2, ar = 1.6, kf = 20000, bf = 1500;
    const double mf = m * ar / (af + ar);
    Table t = ac_table("decoupled body\nbody car front rear m=1200 af=1.2 ar=1.6 decoupled=1\n"
                       "spring sf front 0 k=20000\nspring sr rear 0 k=25000\ndamper bf front 0 b=1500\n"
                       "force push front 0 AC 1\n.ac lin 40 0.1 20\n.print ac vm(front) vp(front) vm(rear)\n");
    ASSERT_EQ(t.rows.size(), 40u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double w = 2 * pi * t.rows[k][0];
        const Complex v = 1.0 / Complex(bf, w * mf - kf / w);
        expect_phasor(t, k, "vm(front)", "vp(front)", v);
        EXPECT_LT(t.rows[k][t.column("vm(rear)")], 1e-12 * std::abs(v));
    }
}

TEST(AcMechanical, BaseExcitation_TransmissibilityOfDisplacementVelocityAcceleration) {
    // A mass on a spring and damper over a base moved by a displacement
    // source of amplitude 1 m: X/Y = (k + j w b)/(k - w^2 m + j w b) for
    // displacement, and the same ratio for velocity and acceleration, whose
    // absolute amplitudes are w|T| and w^2|T|.
    const double m = 300, k = 16000, b = 1000;
    Table t = ac_table("base excitation\ndisplacement y road 0 AC 1\nspring ks body road k=16000\n"
                       "damper bs body road b=1000\nmass mb body m=300\n.ac dec 40 0.1 100\n"
                       ".print ac xm(body) xp(body) vm(body) vp(body) am(body) ap(body) xm(road) vm(road) am(road)\n"
                       "+ vm(body,road) im(ks) ip(ks)\n");
    ASSERT_EQ(t.rows.size(), 3u * 40u + 1u);
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
        const double w = 2 * pi * t.rows[r][0];
        const Complex jw(0.0, w);
        const Complex transmissibility = Complex(k, w * b) / Complex(k - w * w * m, w * b);
        expect_phasor(t, r, "xm(body)", "xp(body)", transmissibility);
        expect_phasor(t, r, "vm(body)", "vp(body)", jw * transmissibility);
        expect_phasor(t, r, "am(body)", "ap(body)", jw * jw * transmissibility);
        EXPECT_NEAR(t.rows[r][t.column("xm(road)")], 1.0, 1e-12);
        EXPECT_NEAR(t.rows[r][t.column("vm(road)")], w, 1e-12 * w);
        EXPECT_NEAR(t.rows[r][t.column("am(road)")], w * w, 1e-12 * w * w);
        // Velocity and acceleration transmissibility are the same ratio.
        EXPECT_NEAR(t.rows[r][t.column("vm(body)")] / t.rows[r][t.column("vm(road)")], std::abs(transmissibility),
                    magnitude_tolerance * std::abs(transmissibility));
        EXPECT_NEAR(t.rows[r][t.column("am(body)")] / t.rows[r][t.column("am(road)")], std::abs(transmissibility),
                    magnitude_tolerance * std::abs(transmissibility));
        const double relative_speed = std::abs(jw * (transmissibility - 1.0));
        EXPECT_NEAR(t.rows[r][t.column("vm(body,road)")], relative_speed, magnitude_tolerance * relative_speed);
        // The spring carries k (x_body - x_road).
        expect_phasor(t, r, "im(ks)", "ip(ks)", k * (transmissibility - 1.0));
    }
}

TEST(AcMechanical, DelayedActuators_AddTheLagPhasor) {
    // Node a: a mass and damper pushed by a unit force, V_a = 1/(b_a + j w m_a).
    // Two actuators with a 10 ms delay and gain 2 push nodes b and c (each a
    // mass and damper): one senses the force source itself, the other the
    // damper force b_a V_a, so V_b = 2 e^{-j w tau}/(b_b + j w m_b) and
    // V_c = 2 b_a V_a e^{-j w tau}/(b_c + j w m_c).
    const double ma = 2, ba = 3, mb = 5, bb = 7, mc = 4, bc = 6, tau = 0.01, gain = 2;
    Table t = ac_table("delayed actuators\nmass ma a m=2\ndamper ba a 0 b=3\nforce f1 a 0 AC 1\n"
                       "actuator act1 b 0 sense=i(f1) delay=0.01 gain=2\nmass mb b m=5\ndamper bb b 0 b=7\n"
                       "actuator act2 c 0 sense=i(ba) delay=0.01 gain=2\nmass mc c m=4\ndamper bc c 0 b=6\n"
                       ".ac dec 20 0.1 100\n.print ac vm(a) vp(a) vm(b) vp(b) vm(c) vp(c) im(act2) ip(act2)\n");
    ASSERT_EQ(t.rows.size(), 3u * 20u + 1u);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
        const double w = 2 * pi * t.rows[k][0];
        const Complex lag = std::polar(1.0, -w * tau);
        const Complex va = 1.0 / Complex(ba, w * ma);
        expect_phasor(t, k, "vm(a)", "vp(a)", va);
        expect_phasor(t, k, "vm(b)", "vp(b)", gain * lag / Complex(bb, w * mb));
        expect_phasor(t, k, "vm(c)", "vp(c)", gain * ba * va * lag / Complex(bc, w * mc));
        expect_phasor(t, k, "im(act2)", "ip(act2)", gain * ba * va * lag);
    }
}

}  // namespace
}  // namespace gravelsim
