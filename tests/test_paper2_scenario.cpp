// SPDX-License-Identifier: MIT
// Paper 2 reproduced on the simulated XY ball-screw table: the targets as regression
// tests (LuGre friction unless stated), and float, double and fixed point agreeing.
#include <gtest/gtest.h>

#include "../examples/paper2/scenario.hpp"

namespace {

using namespace paper2;

const Design& design_lugre() {
  static const Design d = run_design(Friction::lugre);
  return d;
}

double radial(const Design& d, Ctrl c, double a, double f) {
  const double period = 1000.0 / f;
  return contour(run_xy<double>(d, c, circle_axis(a, f, false), circle_axis(a, f, true), 2 * period), period,
                 2 * period, a)
      .radial_um;
}

TEST(Paper2Design, ProcedureFindsTheNotchAndAStableGainSet) {
  const Design& d = design_lugre();
  EXPECT_NEAR(d.notch_hz, d.machine.axis(true).nut_mode_hz(), 0.03 * d.machine.axis(true).nut_mode_hz());
  EXPECT_GT(d.d_micro, 0.0);
  EXPECT_GT(d.kpu, 1.0);
  EXPECT_LT(d.params.pi.kp, d.kpu);  // eq. 5
  EXPECT_EQ(ptp::design::pi_gains_from_kpu(d.K, d.params.nct.alpha, 2.0, d.kpu, 4.0).status, ptp::Status::ok);
}

// Issue 16: the procedure on other machines. Every duration is a time: at a 10 kHz loop with a
// heavier table the notch still lands on the nut mode, and the steps and the check pass.
TEST(Paper2Design, AnotherMachineAndLoopRate) {
  Machine m = Machine::paper(Friction::lugre);
  m.loop_hz = 10000.0;
  m.x.table_mass *= 1.5;
  m.y.table_mass *= 1.5;
  const Design d = run_design(m);
  ASSERT_TRUE(d.failure.empty()) << d.failure;
  EXPECT_EQ(d.params.pi.sample_rate_hz, 10000.0);
  EXPECT_EQ(d.params.notch.sample_rate_hz, 10000.0);
  EXPECT_EQ(d.pid.sample_rate_hz, 10000.0);
  EXPECT_EQ(d.params.notch.dwell_samples, 200);  // 20 ms at 10 kHz
  EXPECT_NEAR(d.notch_hz, d.machine.axis(true).nut_mode_hz(), 0.03 * d.machine.axis(true).nut_mode_hz());
  ASSERT_FALSE(d.steps.empty());
  EXPECT_EQ(d.steps.back().step, "check");
  EXPECT_EQ(d.steps.back().status, ptp::Status::ok);
}

// A failed step stops the procedure with a message instead of producing a controller: a drive
// current that cannot break the friction away gives no free deceleration (step I).
TEST(Paper2Design, AFailedStepStopsTheProcedure) {
  DesignChoices c;
  c.step_current = 0.05;  // A: below the breakaway torque of both axes
  const Design d = run_design(Friction::lugre, c);
  EXPECT_TRUE(ptp::is_error(d.status));
  EXPECT_NE(d.failure.find("step I"), std::string::npos) << d.failure;
  ASSERT_EQ(d.steps.size(), 1u);
  EXPECT_FALSE(d.params.nct.spacing > 0.0 && d.params.pi.kp > 0.0);  // no controller came out
}

// The check in motion adapts: on the low-friction variant, with the paper's law (the step's
// one-sample rate fed forward), the design's KP = K_Pu / 4 makes the 100 nm step overshoot, so
// the procedure lowers the gain (margin x 1.5) and the check passes.
TEST(Paper2Design, TheCheckInMotionLowersAGainThatIsTooHigh) {
  Machine m = Machine::paper(Friction::lugre);
  for (auto* p : {&m.x, &m.y}) {
    p->set_lugre(0.5 * p->friction.coulomb, p->pre_sliding());
  }
  DesignChoices paper_law;
  paper_law.gate_jumps = false;
  const Design d = run_design(m, paper_law);
  ASSERT_TRUE(d.failure.empty()) << d.failure;
  EXPECT_GT(d.margin, 4.0);
  EXPECT_EQ(d.steps.back().status, ptp::Status::ok);
  bool adapted = false;
  for (const auto& r : d.steps) adapted = adapted || r.message.find("lowering the gain") != std::string::npos;
  EXPECT_TRUE(adapted);
  for (bool x : {true, false})
    EXPECT_LE(run_step<double>(d, Ctrl::cm_nctf, x, 0.1, 300.0, 0.05).overshoot_um, 0.005);
}

// A heavier X table (mass x2.5): the design's KP = K_Pu / 4 limit-cycles at the nut mode on the
// 5 mm circle (22 um against 0.4 um nominal; the check ran steps and circle B only and said ok).
// The check now runs the sweep's criteria too: it sees the circle, lowers the gain (margin 6,
// the documented remedy) and the circle comes back below 1 um.
TEST(Paper2Design, TheCheckInMotionSeesALimitCycleOnTheFiveMillimetreCircle) {
  Machine m = Machine::paper(Friction::lugre);
  m.x.table_mass *= 2.5;
  const Design d = run_design(m, DesignChoices{});
  ASSERT_TRUE(d.failure.empty()) << d.failure;
  bool saw_circle = false;
  for (const auto& r : d.steps)
    saw_circle = saw_circle || (r.message.find("5 mm circle") != std::string::npos &&
                                r.message.find("lowering the gain") != std::string::npos);
  EXPECT_TRUE(saw_circle);
  EXPECT_NEAR(d.margin, 6.0, 1e-9);
  EXPECT_LT(radial(d, Ctrl::cm_nctf, 5000, 0.5), 1.0);
  DesignChoices unchecked;  // the same design without the check: the limit cycle
  unchecked.check = false;
  EXPECT_GT(radial(run_design(m, unchecked), Ctrl::cm_nctf, 5000, 0.5), 10.0);
}

// The PI-D baseline follows the machine by its stated rule: gains x (J + M r^2) / Km.
TEST(Paper2Design, PidBaselineScalesWithTheMachine) {
  EXPECT_DOUBLE_EQ(design_lugre().pid_scale, 1.0);
  Machine m = Machine::paper(Friction::lugre);
  m.x.inertia *= 2.0;
  m.y.inertia *= 2.0;
  Design d;
  pid_for(m, d);
  EXPECT_NEAR(d.pid_scale, 2.0, 0.02);
  EXPECT_NEAR(d.pid.kp, 2.0 * 0.297, 0.02 * 0.297);
}

TEST(Paper2Contour, ContinuousMotionBeatsConventionalByFiftyOnThe5mmCircle) {
  const double conv = radial(design_lugre(), Ctrl::nctf, 5000, 0.5),
               cm = radial(design_lugre(), Ctrl::cm_nctf, 5000, 0.5);
  EXPECT_NEAR(conv, 206.0, 20.0);  // paper: 206 um
  EXPECT_GE(conv / cm, 50.0);
}

TEST(Paper2Contour, ContinuousMotionBeatsPidTwiceOnInputsAAndB) {
  EXPECT_GE(radial(design_lugre(), Ctrl::pid, 5000, 1.0) / radial(design_lugre(), Ctrl::cm_nctf, 5000, 1.0),
            2.0);
  EXPECT_GE(radial(design_lugre(), Ctrl::pid, 1.0, 0.5) / radial(design_lugre(), Ctrl::cm_nctf, 1.0, 0.5),
            2.0);
}

TEST(Paper2Contour, PidBaselineAndSquareCReproduceThePaper) {
  // the paper's PI-D gains unchanged: input A 25.1 um (Table 4); square C 540/549 um (Table 7)
  EXPECT_NEAR(radial(design_lugre(), Ctrl::pid, 5000, 1.0), 25.1, 0.3 * 25.1);
  for (Ctrl c : {Ctrl::pid, Ctrl::cm_nctf}) {
    const double period = 900.0;
    const auto tr = run_xy<double>(design_lugre(), c, square_axis(5000, 0.9, false),
                                   square_axis(5000, 0.9, true), 2 * period);
    EXPECT_NEAR(contour(tr, period, 2 * period, 0.0, 5000).overshoot_um, 545.0, 0.15 * 545.0) << name(c);
  }
}

TEST(Paper2Contour, NanometreCirclesWithPreSliding) {
  EXPECT_LE(radial(design_lugre(), Ctrl::cm_nctf, 1.0, 0.5) * 1e3, 44.0);   // input B
  EXPECT_LE(radial(design_lugre(), Ctrl::cm_nctf, 5.0, 0.1) * 1e3, 20.0);   // 5 um / 0.1 Hz
  EXPECT_LE(radial(design_lugre(), Ctrl::cm_nctf, 0.1, 0.25) * 1e3, 10.0);  // 100 nm / 0.25 Hz
}

TEST(Paper2Contour, CoulombStickSlipDegradesTheNanometreResults) {
  const Design dc = run_design(Friction::coulomb);
  EXPECT_GT(radial(dc, Ctrl::cm_nctf, 1.0, 0.5), 2 * radial(design_lugre(), Ctrl::cm_nctf, 1.0, 0.5));
}

TEST(Paper2Steps, OneMillimetreWithoutOvershootAnd100nmSmooth) {
  for (bool x : {true, false}) {
    EXPECT_LE(run_step<double>(design_lugre(), Ctrl::cm_nctf, x, 1000.0, 300.0, 0.05).overshoot_um, 0.00124);
    EXPECT_GT(run_step<double>(design_lugre(), Ctrl::pid, x, 1000.0, 300.0, 0.05).overshoot_um, 10.0);
    // CM with its rate through a JumpGate (the design's default): smooth within 5 nm, no
    // overshoot beyond 5 % of the step (issue 16), and as fast as the conventional law, which
    // rises monotonically (within a laser count or two)
    const auto s = run_step<double>(design_lugre(), Ctrl::cm_nctf, x, 0.1, 300.0, 0.05);
    const auto conv = run_step<double>(design_lugre(), Ctrl::nctf, x, 0.1, 300.0, 0.05);
    EXPECT_LE(s.overshoot_um, 0.005);
    EXPECT_LE(s.dip_um, 0.005);
    EXPECT_LE(conv.dip_um, 0.0025);
    EXPECT_LE(s.settle_ms, conv.settle_ms);
    EXPECT_LE(s.settle_ms, 110.0);
  }
}
// The paper's law: the step's backward difference, a one-sample impulse, fed forward. It settles
// sooner, but X rings below the target (the kick on the pre-sliding spring and the nut mode).
TEST(Paper2Steps, ThePapersLawRingsOnX) {
  DesignChoices paper_law;
  paper_law.gate_jumps = false;
  const Design d = run_design(Machine::paper(Friction::lugre), paper_law);
  ASSERT_TRUE(d.failure.empty()) << d.failure;
  const auto sx = run_step<double>(d, Ctrl::cm_nctf, true, 0.1, 300.0, 0.05);
  EXPECT_LE(sx.settle_ms, 100.0);
  EXPECT_LE(sx.overshoot_um, 0.005);
  EXPECT_GT(sx.dip_um, 0.05);
  EXPECT_LT(sx.settle_ms, run_step<double>(design_lugre(), Ctrl::cm_nctf, true, 0.1, 300.0, 0.05).settle_ms);
}

TEST(Paper2ScalarTypes, FloatDoubleAndFixedAgree) {
  const Design& d = design_lugre();
  const auto circle = [&](auto tag) {
    using T = decltype(tag);
    return contour(
               run_xy<T>(d, Ctrl::cm_nctf, circle_axis(1.0, 0.5, false), circle_axis(1.0, 0.5, true), 4000),
               2000, 4000, 1.0)
        .radial_um;
  };
  const double rd = circle(double{}), rf = circle(float{}), rq = circle(Q16{});
  EXPECT_NEAR(rf, rd, 0.003);  // within 3 nm on a 33 nm figure
  EXPECT_NEAR(rq, rd, 0.003);
}

}  // namespace
