// SPDX-License-Identifier: MIT
// ptp_tune frf: a logged excitation (ptp/machine/excitation.hpp) and the loop's response -> the measured
// frequency response with its coherence (ptp::design::estimate_frf), as the FRF table that
// `ptp_tune ilc` and `ptp_tune nct --frf` read, a report and a Bode plot with the coherence.
#include <ptp/design/frf_estimate.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"

namespace tune {
namespace {

/// What one run measured: the points, how they were averaged, and the resonance when asked for.
struct FrfResult {
  ptp::design::FrfEstimateParams params{};
  ptp::design::FrfEstimateResult est{};
  std::vector<ptp::design::FrfEstimate> points;
  bool closed_loop{false};
  int resonance_order{-1};  // -1: not asked
  ptp::design::FrfResonance resonance{};
};

/// The phase unwrapped along frequency (for the plot and the report; the table keeps (-pi, pi]).
std::vector<double> unwrapped_deg(const std::vector<ptp::design::FrfEstimate>& pts) {
  std::vector<double> out;
  double offset = 0.0, prev = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double ph = pts[i].phase_rad + offset;
    if (i > 0) {
      while (ph - prev > 3.141592653589793) ph -= 6.283185307179586, offset -= 6.283185307179586;
      while (ph - prev < -3.141592653589793) ph += 6.283185307179586, offset += 6.283185307179586;
    }
    prev = ph;
    out.push_back(ph * 180.0 / 3.141592653589793);
  }
  return out;
}

FrfResult compute(const Table& t, const std::string& xc, const std::string& uc, const std::string& yc,
                  const ptp::design::FrfEstimateParams& p, double f_lo, double f_hi, double per_decade,
                  int order) {
  FrfResult r;
  r.params = p;
  r.resonance_order = order;
  const auto& x = t.col(xc);
  const auto& u = t.col(uc);
  const auto& y = t.col(yc);
  r.closed_loop = x != u;
  std::vector<double> f(4096);
  f.resize(ptp::design::frf_frequencies(p, f_lo, f_hi, per_decade, f));
  r.points.resize(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) r.points[i].freq_hz = f[i];
  if (!r.points.empty()) r.est = ptp::design::estimate_frf(x, u, y, p, r.points);
  if (order >= 0 && r.est.trusted > 0) r.resonance = ptp::design::frf_resonance(r.points, order, f_lo, f_hi);
  return r;
}

/// The FRF table: what `ptp_tune ilc --in` and `ptp_tune nct --frf` read.
std::string table(const FrfResult& r) {
  std::string s = "freq_hz,magnitude,phase_rad,coherence,magnitude_error,trusted\n";
  for (const auto& q : r.points)
    s += fmt(q.freq_hz) + "," + fmt(q.magnitude) + "," + fmt(q.phase_rad) + "," + fmt(q.coherence) + "," +
         fmt(std::isfinite(q.magnitude_error) ? q.magnitude_error : 1e9) + "," + (q.trusted ? "1" : "0") +
         "\n";
  return s;
}

/// Bands of consecutive untrusted points, "a-b Hz".
std::vector<std::string> untrusted_bands(const FrfResult& r) {
  std::vector<std::string> bands;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    if (r.points[i].trusted) continue;
    std::size_t j = i;
    while (j + 1 < r.points.size() && !r.points[j + 1].trusted) ++j;
    bands.push_back(j == i ? fmt_g(r.points[i].freq_hz) + " Hz"
                           : fmt_g(r.points[i].freq_hz) + "-" + fmt_g(r.points[j].freq_hz) + " Hz");
    i = j;
  }
  return bands;
}

std::string report(const FrfResult& r, const std::string& xc, const std::string& uc, const std::string& yc) {
  const auto& p = r.params;
  std::string s =
      std::string(r.closed_loop ? "Closed loop" : "Open loop") + ": G = " +
      (r.closed_loop ? "S(" + xc + "," + yc + ") / S(" + xc + "," + uc + ")"
                     : "S(" + uc + "," + yc + ") / S(" + uc + "," + uc + ")  (H1)") +
      ", " + std::to_string(r.est.segments) + " segments of " + std::to_string(p.segment_samples) +
      " samples (" + fmt_g(p.sample_rate_hz / static_cast<double>(p.segment_samples)) + " Hz resolution), " +
      (p.hann_window ? "Hann" : "rectangular") + " window, overlap " + fmt_g(p.overlap_fraction) + ".\n\n";
  s += "**" + std::to_string(r.est.trusted) + " of " + std::to_string(r.points.size()) +
       " points trusted** (coherence >= " + fmt_g(p.coherence_min) + "; the design steps use only these)";
  const auto bands = untrusted_bands(r);
  s += bands.empty() ? ".\n\n" : "; not trusted: " + join(bands) + ".\n\n";
  if (r.resonance_order >= 0) {
    if (is_ok(r.resonance.status))
      s += "Resonance: " + fmt(r.resonance.freq_hz) + " Hz, " + fmt(r.resonance.peak_db) +
           " dB above the band's " + "low-frequency level of |G| w^" + std::to_string(r.resonance_order) +
           ".\n\n";
    else
      s += "Resonance: none found (no trusted peak of |G| w^" + std::to_string(r.resonance_order) +
           " at least 6 dB above the band's low end, inside the band).\n\n";
  }
  const auto ph = unwrapped_deg(r.points);
  s += "| f Hz | magnitude | dB | phase deg | coherence | rel. error | trusted |\n| --- | --- | --- | --- | "
       "--- | --- | --- "
       "|\n";
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const auto& q = r.points[i];
    char b[200];
    std::snprintf(b, sizeof b, "| %.4g | %.4g | %.2f | %.1f | %.3f | %.3g | %s |\n", q.freq_hz, q.magnitude,
                  q.magnitude > 0.0 ? 20.0 * std::log10(q.magnitude) : -999.0, ph[i], q.coherence,
                  q.magnitude_error, q.trusted ? "yes" : "no");
    s += b;
  }
  return s;
}

/// The Bode plot's CSV (tools/plot_tune.py draws magnitude, phase and coherence).
std::string plot(const FrfResult& r) {
  std::string s = "freq_hz,magnitude_db,phase_deg,coherence,trusted\n";
  const auto ph = unwrapped_deg(r.points);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const auto& q = r.points[i];
    s += fmt(q.freq_hz) + "," + fmt(q.magnitude > 0.0 ? 20.0 * std::log10(q.magnitude) : -300.0) + "," +
         fmt(ph[i]) + "," + fmt(q.coherence) + "," + (q.trusted ? "1" : "0") + "\n";
  }
  return s;
}

void run(Run& run) {
  const Options& o = run.opt;
  const std::string xc = o.has("excitation") ? o.str("excitation") : "excitation";
  const std::string uc = o.has("input") ? o.str("input") : "command";
  const std::string yc = o.has("output") ? o.str("output") : "position";
  Table t;
  if (std::string err; !read_csv(run.in, {xc, uc, yc}, t, err)) throw Stop{2, err};
  ptp::design::FrfEstimateParams p;
  const double period = o.ranged("period", 0.0, 1e-7, 1.0, false, true);
  p.sample_rate_hz = 1.0 / period;
  p.segment_samples = static_cast<std::size_t>(o.whole("segment", 4096, 16, 1L << 22));
  p.overlap_fraction = o.ranged("overlap", 0.5, 0.0, 0.9);
  const std::string window = o.has("window") ? o.str("window") : "hann";
  if (window != "hann" && window != "rect")
    throw Stop{2,
               "--window " + window + ": hann or rect (rect for a periodic excitation filling the segment)"};
  p.hann_window = window == "hann";
  const std::string detrend = o.has("detrend") ? o.str("detrend") : "linear";
  if (detrend == "none")
    p.detrend = ptp::design::Detrend::none;
  else if (detrend == "mean")
    p.detrend = ptp::design::Detrend::mean;
  else if (detrend == "linear")
    p.detrend = ptp::design::Detrend::linear;
  else
    throw Stop{2, "--detrend " + detrend + ": none, mean or linear"};
  p.skip_samples =
      static_cast<std::size_t>(std::llround(o.ranged("skip-s", 0.0, 0.0, 1e6) * p.sample_rate_hz));
  p.coherence_min = o.ranged("coherence", 0.9, 0.01, 0.999);
  const double nyq = 0.5 * p.sample_rate_hz;
  const double f_lo = o.ranged("f-min", p.sample_rate_hz / static_cast<double>(p.segment_samples), 1e-6, nyq);
  const double f_hi = o.ranged("f-max", 0.45 * p.sample_rate_hz, f_lo, nyq);
  const double per_decade = o.ranged("per-decade", 20.0, 1.0, 1000.0);
  const int order = static_cast<int>(o.whole("resonance-order", -1, -1, 4));
  if (run.machine.rate_hz > 0.0 && std::fabs(period * run.machine.rate_hz - 1.0) > 0.01)
    throw Stop{2, "--period " + fmt_g(period) + " s contradicts loop.rate_hz = " +
                      fmt_g(run.machine.rate_hz) + " (" + run.machine.rate_where + ")"};
  for (const auto& [c, v] : {std::pair{xc, &t.col(xc)}, std::pair{uc, &t.col(uc)}, std::pair{yc, &t.col(yc)}})
    for (std::size_t i = 0; i < v->size(); ++i)
      if (!std::isfinite((*v)[i]))
        throw Stop{2, run.in + ", row " + std::to_string(i + 1) + ": column '" + c + "' is not finite"};
  const FrfResult r = compute(t, xc, uc, yc, p, f_lo, f_hi, per_decade, order);
  const std::size_t need = p.skip_samples + p.min_segments * p.hop() + p.segment_samples - p.hop();
  if (r.points.empty())
    throw Stop{2, "no frequency on the segment's bins in " + fmt_g(f_lo) + "-" + fmt_g(f_hi) +
                      " Hz (resolution " + fmt_g(p.sample_rate_hz / static_cast<double>(p.segment_samples)) +
                      " Hz): widen the band or lengthen --segment"};
  if (r.est.status == ptp::Status::not_ready)
    throw Stop{2, run.in + ": " + std::to_string(t.rows()) + " rows give fewer than " +
                      std::to_string(p.min_segments) + " segments of " + std::to_string(p.segment_samples) +
                      " (after --skip-s): log at least " + std::to_string(need) +
                      " samples, or shorten --segment"};
  if (is_error(r.est.status) && r.est.status != ptp::Status::ill_conditioned)
    throw Stop{2, run.in + ": the estimate failed (" + std::string(ptp::to_string(r.est.status)) + ")"};
  if (r.est.trusted == 0)  // nothing a design could use: no table
    throw Stop{3, run.in + ": no point reaches coherence " + fmt_g(p.coherence_min) +
                      ": nothing written. Raise the excitation's amplitude, log longer, or check that '" +
                      xc + "' is the signal that was injected"};
  run.out.text = table(r);
  run.out.report += report(r, xc, uc, yc);
  run.out.plot = plot(r);
  std::fprintf(stderr, "ptp_tune frf: %zu of %zu points trusted (coherence >= %g), %zu segments\n",
               r.est.trusted, r.points.size(), p.coherence_min, r.est.segments);
  if (r.resonance_order >= 0 && is_ok(r.resonance.status))
    std::fprintf(stderr, "ptp_tune frf: resonance at %g Hz (%.1f dB)\n", r.resonance.freq_hz,
                 r.resonance.peak_db);
}

}  // namespace

const Command& frf_command() {
  static const Command c{
      "frf",
      "ptp_tune frf: a logged excitation -> the measured FRF with its coherence (ptp::design::estimate_frf)\n"
      "  --in FILE     columns excitation, command, position: per sample, what the Excitation block "
      "injected,\n"
      "                the command the plant received and its position relative to the start (closed "
      "loop:\n"
      "                G = S(x,y)/S(x,u), unbiased by the loop's noise; open loop: give --input "
      "excitation)\n"
      "  --out FILE    the FRF table: freq_hz, magnitude, phase_rad, coherence, magnitude_error, trusted\n"
      "  --period T    the loop's sample period, s (required; --machine gives it)\n"
      "  --excitation C --input C --output C   other column names\n"
      "  --segment N (4096)  --overlap F (0.5)  --window hann|rect  --detrend none|mean|linear (linear)\n"
      "  --skip-s T (0)  the transient before the first segment\n"
      "  --f-min F (one bin)  --f-max F (0.45 rate)  --per-decade N (20)  --coherence G (0.9)\n"
      "  --resonance-order K  report the peak of |G| w^K (2: current -> position, 1: velocity -> position)",
      {"period", "excitation", "input", "output", "segment", "overlap", "window", "detrend", "skip-s",
       "coherence", "f-min", "f-max", "per-decade", "resonance-order"},
      {},
      run};
  return c;
}

}  // namespace tune
