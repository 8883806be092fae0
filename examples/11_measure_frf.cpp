// SPDX-License-Identifier: MIT
// 11: measuring the frequency response with the loop closed. An Excitation block's PRBS is added to
// the P loop's output and its slow motion to the reference (integer counts), so friction slides
// instead of sticking; design::estimate_frf turns the excitation, the command and the position
// into G with a coherence per point. On a machine the three columns come from the log ring
// (ptp_tune frf reads them); here from paper 1's simulated stage. `11_measure_frf LOG.csv` also
// writes the log for ptp_tune frf.
// expect: [0-9]+ of [0-9]+ points trusted.*10 Hz: .* dB, .* deg from the model
#include <ptp/axis/position.hpp>
#include <ptp/design/frf_estimate.hpp>
#include <ptp/machine/excitation.hpp>
#include <ptp/sim/frf.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  constexpr double kCount = 0.5e-6, kRate = 1000.0, kKp = 150.0;  // m per count, Hz, 1/s
  ptp::sim::LinearStageParams params;
  params.substeps = 200;  // the simulator's Euler steps resolve 500 Hz (5 degrees at 20)
  ptp::sim::LinearStage stage;
  ptp::Excitation<double, ptp::excite::Prbs> ex;  // 0.005 m/s, period 2^17 - 1, 10 mm/s motion
  if (ptp::is_error(stage.set_params(params)) ||
      ptp::is_error(ex.set_params(
          {.amplitude = 0.005, .prbs_order = 17, .repeats = 0, .motion_counts_per_s = 0.010 / kCount})))
    return 1;
  const auto counts = [&](double m) { return ptp::Position::from_counts(std::llround(m / kCount)); };
  const ptp::Position start = counts(stage.measured());
  ptp::Position ref = start, pos = start;
  std::vector<double> x, u, y;  // the log: excitation, command, position from the start
  for (int k = 0; k < 120000; ++k) {
    const double e = (ref - pos).to_double() * kCount;  // exact in counts, then m
    x.push_back(ex.step());
    u.push_back(kKp * e + 0.010 + x.back());  // P, the motion's speed as feedforward, the excitation
    y.push_back((pos - start).to_double() * kCount);
    ref = ref + ex.motion();
    pos = counts(stage.step(u.back()));
  }
  if (argc > 1)
    if (FILE* f = std::fopen(argv[1], "w")) {
      std::fprintf(f, "excitation,command,position\n");
      for (std::size_t k = 0; k < x.size(); ++k) std::fprintf(f, "%.9g,%.9g,%.9g\n", x[k], u[k], y[k]);
      std::fclose(f);
    }
  const ptp::design::FrfEstimateParams p{.sample_rate_hz = kRate,
                                         .segment_samples = 4096,
                                         .detrend = ptp::design::Detrend::linear,  // the slow motion's ramp
                                         .skip_samples = 1000};
  std::vector<double> f(100);
  f.resize(ptp::design::frf_frequencies(p, 1.0, 450.0, 20.0, f));
  std::vector<ptp::design::FrfEstimate> g(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) g[i].freq_hz = f[i];
  const auto r = ptp::design::estimate_frf(x, u, y, p, g);
  std::printf("%s: %zu of %zu points trusted (coherence >= %.1f), %zu averages\n", ptp::to_string(r.status),
              r.trusted, g.size(), p.coherence_min, r.segments);
  for (const auto& q : g)
    if (q.freq_hz > 9.5 && q.freq_hz < 10.5) {
      const auto m = ptp::sim::linear_stage_frf_sampled(params, q.freq_hz);
      std::printf("at %.0f Hz: %+.2f dB, %+.1f deg from the model (coherence %.3f)\n", q.freq_hz,
                  20.0 * std::log10(q.magnitude / m.magnitude),
                  std::remainder(q.phase_rad - m.phase_rad, 6.283185307179586) * 57.29577951308232,
                  q.coherence);
    }
  return is_ok(r.status) && r.trusted > g.size() / 2 ? 0 : 1;
}
