// SPDX-License-Identifier: MIT
// ptp_tune nct: an open-loop step record -> the NCT table, K and alpha (paper 2, Sec. 3.2 step I),
// the notch and d_micro (step IV).
#include <ptp/design/frf_estimate.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"
#include "tune_lib.hpp"

namespace tune {
namespace {

void header(const NctResult& r, Header& h) {
  h.line("#include <ptp/paper2/nct_table.hpp>\n")
      .line("// Controller units: um, ms, A (docs/paper2.md). Configure at run time with set_params(kNct),")
      .line("// or at compile time (no design math in the image, ptp/core/compile_time.hpp):")
      .line("//   constinit auto g_nct = ptp::make_configured<ptp::NctTable<T, " +
            std::to_string(kNctPoints) + ">>(kNct);");
  const std::string rates = join(r.nct.rate);
  h.line("inline constexpr ptp::NctTableParams<" + std::to_string(kNctPoints) + "> kNct{.spacing = " +
         fmt(r.nct.spacing) + ", .rate = {" + rates + "}, .alpha = " + fmt(r.nct.alpha) + "};");
  h.num("kNctK", r.K, "eq. 1 K, (um/ms)/A").num("kNctAlphaFit", r.alpha_fit, "eq. 1 alpha of the step, 1/ms");
  h.num("kNotchHz", r.notch_hz,
        r.notch_from_frf       ? "the nut mode: the measured FRF's resonance (--frf)"
        : r.mode_error.empty() ? "step IV: the nut mode (0: none in the step's deflection)"
                               : "step IV FAILED (see the report): no notch")
      .num("kDMicroUm", r.d_micro_um, "micro-dynamic range, um");
}

std::string report(const NctResult& r) {
  std::string s = "| result | value |\n| --- | --- |\n| sample period | " + fmt(r.period_ms) +
                  " ms |\n| NCT top speed | " + fmt(r.top_speed) + " mm/s |\n| grid | " + fmt(r.nct.spacing) +
                  " um x " + std::to_string(kNctPoints) + " |\n| alpha (chord) | " + fmt(r.nct.alpha * 1e3) +
                  " 1/s |\n| K (eq. 1) | " + fmt(r.K) + " (mm/s)/A |\n| alpha of the step | " +
                  fmt(r.alpha_fit * 1e3) + " 1/s |\n| notch | " + fmt(r.notch_hz) + " Hz |\n| d_micro | " +
                  fmt(r.d_micro_um) + " um |\n| step IV | " + ptp::to_string(r.mode.status) +
                  ", confidence " + fmt(r.mode.confidence) + " (" + r.mode_method + "; crossings " +
                  fmt(r.mode.crossings_hz) + " Hz, spectrum " + fmt(r.mode.spectral_hz) + " Hz) |\n";
  if (!r.mode_error.empty()) s += "\n**Warning.** " + r.mode_error + "; no notch.\n";
  return s;
}

std::string plot(const NctResult& r) {
  std::string s = "distance_um,nct_speed_mm_s\n";
  for (std::size_t i = 0; i < kNctPoints; ++i)
    s += fmt(r.nct.spacing * static_cast<double>(i)) + "," + fmt(r.nct.rate[i]) + "\n";
  return s;
}

/// The notch from a measured FRF (ptp_tune frf's table, current -> position): its resonance over
/// the trusted points, the peak of |G| w^2.
ptp::design::FrfResonance frf_notch(const std::string& path, double coherence_min) {
  Table t;
  if (std::string err; !read_csv(path, {"freq_hz", "magnitude", "phase_rad", "coherence"}, t, err))
    throw Stop{2, err};
  std::vector<ptp::design::FrfEstimate> pts(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    pts[i].freq_hz = t.col("freq_hz")[i];
    pts[i].magnitude = t.col("magnitude")[i];
    pts[i].phase_rad = t.col("phase_rad")[i];
    pts[i].coherence = t.col("coherence")[i];
    pts[i].trusted = pts[i].coherence >= coherence_min;
  }
  if (pts.size() < 3) throw Stop{2, path + ": " + std::to_string(pts.size()) + " FRF points: at least 3"};
  const auto r = ptp::design::frf_resonance(pts, 2, pts.front().freq_hz, pts.back().freq_hz);
  if (r.status == ptp::Status::invalid_parameter)
    throw Stop{2, path + ": the FRF's frequencies must be > 0 and ascending"};
  return r;
}

void run(Run& run) {
  auto r = tune_nct(run.table, run.opt.ranged("chord", 50.0, 1e-3, 1e6));
  if (!r.error.empty()) throw Stop{2, run.in + ": " + r.error};
  // the stated units (t_s in s, positions in um): a log in ms or mm gives K 1000x off, so a
  // sample period or a top speed no control loop has is refused, naming the unit to check
  if (!(r.period_ms >= 1e-3 && r.period_ms <= 10.0))
    throw Stop{2, run.in + ": a sample period of " + fmt_g(r.period_ms) +
                      " ms (t_s) is not a control loop's (1 us .. 10 ms): is t_s in seconds?"};
  if (!(r.top_speed >= 0.5 && r.top_speed <= 1e4))
    throw Stop{2, run.in + ": the free deceleration starts at " + fmt_g(r.top_speed) +
                      " mm/s (0.5 .. 10000 expected): is position_um in um?"};
  if (const ptp::ErrorInfo e = r.nct.check(); ptp::is_error(e.status)) throw untrusted("the NCT table", e);
  if (run.machine.rate_hz > 0.0 && std::fabs(r.period_ms * 1e-3 * run.machine.rate_hz - 1.0) > 0.01)
    throw Stop{2, "the log's sample period " + fmt_g(r.period_ms) + " ms (t_s of " + run.in +
                      ") contradicts loop.rate_hz = " + fmt_g(run.machine.rate_hz) + " (" +
                      run.machine.rate_where + ")"};
  // a measured FRF: its resonance is the notch (the step's estimate is kept beside it); the step's
  // swing sizes d_micro, so without one the range is given by hand
  if (run.opt.has("frf")) {
    const std::string path = run.opt.str("frf");
    const auto res = frf_notch(path, run.opt.ranged("coherence", 0.9, 0.01, 0.999));
    const double step_hz = r.mode_error.empty() ? r.notch_hz : 0.0;
    if (!is_ok(res.status)) {
      std::fprintf(stderr, "ptp_tune nct: warning: %s: no resonance among the trusted points%s\n",
                   path.c_str(), step_hz > 0.0 ? "; the notch is step IV's" : "");
      run.out.report += "Measured FRF `" + path + "`: no resonance among its trusted points.\n\n";
    } else {
      run.out.report += "Measured FRF `" + path + "`: resonance at " + fmt(res.freq_hz) + " Hz (" +
                        fmt_g(res.peak_db) +
                        " dB); step IV: " + (step_hz > 0.0 ? fmt(step_hz) + " Hz" : std::string("none")) +
                        ". The notch is the FRF's.\n\n";
      if (step_hz > 0.0 && std::fabs(step_hz / res.freq_hz - 1.0) > 0.03)
        std::fprintf(
            stderr,
            "ptp_tune nct: warning: step IV's mode %g Hz and the measured FRF's %g Hz differ by %.0f %%: "
            "the notch takes the FRF's\n",
            step_hz, res.freq_hz, 100.0 * std::fabs(step_hz / res.freq_hz - 1.0));
      if (step_hz == 0.0) {
        if (!run.opt.has("d-micro-um"))
          throw Stop{
              2,
              "the notch comes from " + path + " (" + fmt_g(res.freq_hz) +
                  " Hz), but the step shows no "
                  "swing to size the micro-dynamic range from: give --d-micro-um (the error below which the "
                  "notch acts)"};
        r.d_micro_um = run.opt.ranged("d-micro-um", 0.0, 1e-6, 1e6);
      }
      r.notch_hz = res.freq_hz;
      r.mode_error.clear();
      r.notch_from_frf = true;
    }
  }
  // step IV failed: the NCT is still good; no notch comes out, and that is said, not implied
  if (!r.mode_error.empty())
    std::fprintf(stderr,
                 "ptp_tune nct: warning: %s: %s; kNotchHz = 0 (no notch): if the machine has a nut mode, "
                 "give the notch by hand (paper 2 takes step IV from the X axis's step)\n",
                 run.in.c_str(), r.mode_error.c_str());
  header(r, run.out.header);
  run.out.report += report(r);
  run.out.plot = plot(r);
}

}  // namespace

const Command& nct_command() {
  static const Command c{
      "nct",
      "ptp_tune nct: open-loop step record -> NCT table, K, alpha (Sec. 3.2 I), notch and d_micro (IV)\n"
      "  --in FILE     columns t_s, current_A, position_um and velocity_um_s or motor_um: a constant "
      "current,\n"
      "                then the drive cut to 0 (the free deceleration is the NCT)\n"
      "  --chord S     slope of the NCT near the origin, 1/s (alpha; default 50)\n"
      "  --frf FILE    a measured FRF of current -> position (ptp_tune frf): the notch is its resonance\n"
      "                (the peak of |G| w^2 over the points of coherence >= --coherence, 0.9)\n"
      "  --d-micro-um D  the notch's micro-dynamic range when the step shows no swing to size it",
      {"chord", "frf", "coherence", "d-micro-um"},
      {"t_s", "current_A", "position_um"},
      run};
  return c;
}

}  // namespace tune
