// SPDX-License-Identifier: MIT
// ptp_record_inputs — record what the controllers see in closed loop on the simulated plants,
// for the instruction counts (bench/kernels.hpp): every kernel is timed on these samples, so
// every branch a real run takes (saturation, the PI freeze, the notch switching on, fading out
// and off) is in the measurement, not only the cheap path.
//
//   ptp_record_inputs            print bench/recorded_inputs.hpp
//   ptp_record_inputs --check F  exit 1 when F differs from what the simulation gives now
//
// Paper 1 (counts, 1 kHz): the stage under P + FirIncrement<10,8> + tail + SMC, two moves of
// case 2 (2 mm out, 4 mm back). Paper 2 (the laser's and the motor encoder's counts, and what
// the controller got from them in um and um/ms, 5 kHz): the X axis under CM-NCTF as the
// design procedure builds it, with the paper's law (no JumpGate), a 100 um step (current saturated, PI
// frozen, then settling until the notch switches on), a 1 um step (the notch fades out and comes back) and
// the start of the 5 mm circle (tracking). The design itself (NCT, PI, notch) is written out too: the kernels
// run the controller that produced these samples.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../examples/paper1/scenario.hpp"
#include "../examples/paper2/scenario.hpp"

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  std::string s = b;
  if (s.find_first_of(".en") == std::string::npos) s += ".0";  // a double literal
  return s;
}

void array(std::ostringstream& o, const char* name, const std::vector<double>& v) {
  o << "inline constexpr std::array<double, " << v.size() << "> " << name << "{";
  for (std::size_t i = 0; i < v.size(); ++i) o << (i % 6 == 0 ? "\n    " : " ") << num(v[i]) << ",";
  o << "};\n";
}

// Paper 1: reference 8 samples ahead (the longest look-ahead of the kernels), reference, measured.
void paper1_samples(std::ostringstream& o) {
  using namespace paper1;
  Setup s;
  s.seeds = 1;
  Moves m(0.0);
  ptp_examples::require(m.add({s.pre_roll_s, 0.002, 0.015}), "move 1");
  ptp_examples::require(m.add_to(-0.002, 0.2, 0.020), "move 2");
  std::vector<double> c(kExampleFirCoeffs.begin(), kExampleFirCoeffs.end());
  c.push_back(1.07);  // the tail gain
  const Trace tr = run_our_fir<double>(s, c, m, 0.4, 1);
  std::vector<double> ahead, ref, x;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    ahead.push_back(m.at(static_cast<double>(k + 8) * kT).x / kCount);
    ref.push_back(tr.xr[k] / kCount);
    x.push_back(tr.x[k] / kCount);
  }
  o << "// paper 1: " << ref.size() << " samples at 1 kHz, counts (0.5 um)\n";
  array(o, "p1_ref_ahead", ahead);
  array(o, "p1_ref", ref);
  array(o, "p1_x", x);
  o << "// the feedforward that ran them: FirIncrement<10,8> coefficients and the tail\n";
  array(o, "p1_fir_inc", std::vector<double>(kExampleFirCoeffs.begin(), kExampleFirCoeffs.end()));
  o << "inline constexpr double p1_tail_pole = " << num(s.tail_pole()) << ";\n";
  o << "inline constexpr double p1_tail_gain = " << num(c.back()) << ";\n";
}

void paper2_samples(std::ostringstream& o) {
  using namespace paper2;
  // the paper's law (no JumpGate): the steps' one-sample rates reach the controller, so the 1 um
  // step switches the notch off on the rate and the replay below feeds the same raw rates
  DesignChoices paper_law;
  paper_law.gate_jumps = false;
  const Design d = run_design(Machine::paper(Friction::lugre), paper_law);
  ptp_examples::require(d.status, "paper 2 design");
  std::vector<double> xr, x, e, rate, v, up, u;
  const auto take = [&](const AxisRef& r, std::size_t n, double shift_counts) {
    const AxisRef hold{};
    const XYTrace tr = run_xy<double>(d, Ctrl::cm_nctf, r, hold, static_cast<double>(n) * kT);
    // the same controller replayed on its own inputs gives its inner signals exactly
    ptp::NctfController<double, kNct, ptp::nctf::ContinuousMotion> c;
    ptp_examples::configure(c, d.params);
    for (std::size_t k = 0; k < n; ++k) {
      if (c.step(tr.ex[k], tr.rate_x[k], tr.vx[k]) != tr.ux[k]) {
        std::fprintf(stderr, "ptp_record_inputs: the replayed controller differs from the run at %zu\n", k);
        std::exit(1);
      }
      xr.push_back(tr.xr_counts[k] + shift_counts);
      x.push_back(tr.x_counts[k] + shift_counts);
      e.push_back(tr.ex[k]);
      rate.push_back(tr.rate_x[k]);
      v.push_back(tr.vx[k]);
      up.push_back(c.nct_deviation());
      u.push_back(c.pi().output());
    }
  };
  const double shift = std::nearbyint(100.0 / d.machine.laser_count_um(true));  // 100 um in counts
  take(AxisRef{AxisRef::step, {}, {}, 0.0, 100.0, 2.0}, 700, 0.0);  // saturation, freeze, notch on
  take(AxisRef{AxisRef::step, {}, {}, 0.0, 1.0, 1.0}, 300, shift);  // fade out, back on
  take(circle_axis(5000.0, 0.5, false), 300, 0.0);                  // tracking
  o << "// paper 2: " << xr.size()
    << " samples at 5 kHz on the X axis: the reference and the laser in its\n"
       "// counts (from the axis's origin), and what the controller got: the error in um, the\n"
       "// reference rate and the velocity in um/ms; its inner signals\n";
  o << "inline constexpr double p2_laser_count_um = " << num(d.machine.laser_count_um(true)) << ";\n";
  array(o, "p2_ref_counts", xr);
  array(o, "p2_x_counts", x);
  array(o, "p2_e", e);
  array(o, "p2_ref_rate", rate);
  array(o, "p2_v", v);
  array(o, "p2_up", up);
  array(o, "p2_u", u);
  const auto& p = d.params;
  o << "// the CM-NCTF design that ran them (paper 2, steps I-IV)\n";
  o << "inline constexpr double p2_nct_spacing = " << num(p.nct.spacing) << ";\n";
  o << "inline constexpr double p2_nct_alpha = " << num(p.nct.alpha) << ";\n";
  array(o, "p2_nct_rate", std::vector<double>(p.nct.rate.begin(), p.nct.rate.end()));
  o << "inline constexpr ptp::PiFreezeParams p2_pi{\n    .kp = " << num(p.pi.kp)
    << ", .ki_per_s = " << num(p.pi.ki_per_s) << ", .output_limit = " << num(p.pi.output_limit)
    << ", .sample_rate_hz = " << num(p.pi.sample_rate_hz) << "};\n";
  const auto& n = p.notch;
  o << "inline constexpr ptp::ConditionalNotchParams p2_notch{\n    .freq_hz = " << num(n.freq_hz)
    << ", .zeta = " << num(n.zeta) << ", .sample_rate_hz = " << num(n.sample_rate_hz)
    << ", .d_micro = " << num(n.d_micro) << ",\n    .hysteresis = " << num(n.hysteresis)
    << ", .require_rest = " << (n.require_rest ? "true" : "false") << ", .rest_rate = " << num(n.rest_rate)
    << ", .fade_samples = " << n.fade_samples << ", .dwell_samples = " << n.dwell_samples << "};\n";
}

std::string generate() {
  std::ostringstream o;
  o << "// SPDX-License-Identifier: MIT\n"
       "// Generated by ptp_record_inputs (bench/record_inputs.cpp): do not edit. ctest\n"
       "// bench.recorded_inputs_current fails when the simulation no longer gives these values.\n"
       "// clang-format off\n"
       "#pragma once\n\n#include <ptp/paper2/conditional_notch.hpp>\n#include "
       "<ptp/paper2/pi_freeze.hpp>\n\n#include "
       "<array>\n\n"
       "namespace ptp_bench::recorded {\n\n";
  paper1_samples(o);
  o << "\n";
  paper2_samples(o);
  o << "\n}  // namespace ptp_bench::recorded\n// clang-format on\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string text = generate();
  if (argc == 3 && std::string(argv[1]) == "--check") {
    std::ifstream in(argv[2]);
    std::stringstream have;
    have << in.rdbuf();
    if (have.str() == text) return 0;
    std::fprintf(stderr, "%s is not what the simulation records now: run tools/make_docs.sh\n", argv[2]);
    return 1;
  }
  if (argc != 1) {
    std::fprintf(stderr, "usage: ptp_record_inputs [--check FILE]\n");
    return 2;
  }
  std::fputs(text.c_str(), stdout);
  return 0;
}
