// SPDX-License-Identifier: MIT
// ptp_paper2 — reproduces Sato & Maeda (NCTF / Continuous Motion NCTF) on the simulated XY
// ball-screw table: the design procedure of Sec. 3.2, circles (conventional vs CM), inputs A
// and B (PI-D vs CM), squares C and D, 1 mm and 100 nm steps, the 5 um and 100 nm circles,
// with LuGre (pre-sliding) and Coulomb friction. Prints paper-vs-ours tables.
//
//   ptp_paper2 [--friction lugre|coulomb] [--config FILE] [--set key=value]... [--csv DIR]
//              [--json FILE] [--quick]
//
// The experiments are computed in experiments.hpp, the procedure of --sweep in procedure.hpp, the
// keys read in settings.hpp: this file prints.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../common/field_table.hpp"
#include "../common/host_io.hpp"
#include "../common/param_keys.hpp"
#include "experiments.hpp"
#include "procedure.hpp"
#include "settings.hpp"

using namespace paper2;

namespace {

const char* ctrl_label(Ctrl c) {
  return c == Ctrl::nctf ? "conventional NCTF" : c == Ctrl::cm_nctf ? "CM-NCTF" : "PI-D";
}

void print_results(const Results& R, const char* fr) {
  std::printf(
      "\nContouring (%s friction): max tracking error per axis and max radial error (circles) or trajectory\n"
      "overshoot (squares, the diamond |x| + |y| = A), over the second period\n",
      fr);
  std::printf("  %-20s %-18s | %12s | %10s %10s %12s\n", "input", "controller", "paper", "max|ex|", "max|ey|",
              "radial/over");
  for (const auto& r : R.contours) {
    const bool sq = r.input == "C" || r.input == "D";
    const auto fmt = [](double v) {
      static char b[2][32];
      static int i = 0;
      i ^= 1;
      if (std::isnan(v))
        std::snprintf(b[i], 32, "%12s", "-");
      else if (v < 1.0)
        std::snprintf(b[i], 32, "%9.1f nm", v * 1e3);
      else
        std::snprintf(b[i], 32, "%9.2f um", v);
      return b[i];
    };
    std::printf("  %-20s %-18s | %s | %10s ", r.input.c_str(), ctrl_label(r.ctrl), fmt(r.paper),
                fmt(r.c.max_x_um));
    std::printf("%10s %s\n", fmt(r.c.max_y_um), fmt(sq ? r.c.overshoot_um : r.c.radial_um));
  }
  const auto find = [&](const char* in, Ctrl c) {
    for (const auto& r : R.contours)
      if (r.input == in && r.ctrl == c) return r.c.radial_um;
    return static_cast<double>(NAN);
  };
  std::printf(
      "  ratios: conventional / CM on circle_5mm_0.5Hz = %.1f (paper %.1f, target >= 50); PI-D / CM on A = "
      "%.1f"
      " (paper %.1f), on B = %.1f (paper %.1f) (targets >= 2)\n",
      find("circle_5mm_0.5Hz", Ctrl::nctf) / find("circle_5mm_0.5Hz", Ctrl::cm_nctf), 206.0 / 3.891,
      find("A", Ctrl::pid) / find("A", Ctrl::cm_nctf), 25.1 / 3.81,
      find("B", Ctrl::pid) / find("B", Ctrl::cm_nctf), 0.1267 / 0.0436);
  std::printf(
      "\nSteps (%s friction): overshoot and settling within 5 %% of the step (paper: CM-NCTF no overshoot on "
      "1 mm,\n"
      "PI-D overshoots; 100 nm: smooth, CM's one-sample impulse does not hurt)\n",
      fr);
  std::printf("  %-8s %-4s %-18s | %12s %12s %14s\n", "step", "axis", "controller", "overshoot", "settle ms",
              "fall back");
  for (const auto& s : R.steps) {
    char ov[32];
    if (s.size_um < 1.0)
      std::snprintf(ov, 32, "%9.2f nm", s.r.overshoot_um * 1e3);
    else
      std::snprintf(ov, 32, "%9.3f um", s.r.overshoot_um);
    char dip[32];
    if (s.size_um < 1.0)
      std::snprintf(dip, 32, "%11.2f nm", s.r.dip_um * 1e3);
    else
      std::snprintf(dip, 32, "%11.3f um", s.r.dip_um);
    std::printf("  %-8s %-4s %-18s | %12s %12.1f %14s\n", s.size_um > 1 ? "1 mm" : "100 nm",
                s.x_axis ? "x" : "y", ctrl_label(s.ctrl), ov, s.r.settle_ms, dip);
  }
  std::printf("  conditional notch (X): active %.0f %% of the 5 mm circle (gated on the reference at rest)\n",
              100 * R.notch_on_circle);
}

/// The run's verdict: the sweep's criteria (sweep_one) on this machine's results, one line each.
/// Returns the number of criteria missed.
std::size_t print_verdict(const Design& d, const Results& R, bool gate_jumps) {
  const auto find = [&](const char* in, Ctrl c) {
    for (const auto& r : R.contours)
      if (r.input == in && r.ctrl == c) return r.c.radial_um;
    return static_cast<double>(NAN);
  };
  std::vector<std::pair<bool, std::string>> rows;
  const auto add = [&](bool pass, const std::string& what) { rows.emplace_back(pass, what); };
  char b[200];
  const double mode = d.machine.axis(true).nut_mode_hz();
  std::snprintf(b, sizeof b, "the notch within 3 %% of the X nut mode (%.1f Hz; the notch %.1f Hz)", mode,
                d.params.use_notch ? d.notch_hz : 0.0);
  add(d.params.use_notch && std::fabs(d.notch_hz - mode) <= 0.03 * mode, b);
  const double cv = find("circle_5mm_0.5Hz", Ctrl::nctf) / find("circle_5mm_0.5Hz", Ctrl::cm_nctf);
  std::snprintf(b, sizeof b, "conventional / CM on the 5 mm circle >= 50 (%.1f)", cv);
  add(cv >= 50.0, b);
  for (const char* in : {"A", "B"}) {
    const double r = find(in, Ctrl::pid) / find(in, Ctrl::cm_nctf);
    std::snprintf(b, sizeof b, "PI-D / CM on %s >= 2 (%.2f)", in, r);
    add(r >= 2.0, b);
  }
  double over1 = 0, over100 = 0, settle100 = 0, dip100 = 0;
  for (const auto& st : R.steps) {
    if (st.ctrl != Ctrl::cm_nctf) continue;
    if (st.size_um > 1.0) {
      over1 = std::max(over1, st.r.overshoot_um / st.size_um);
    } else {
      over100 = std::max(over100, st.r.overshoot_um);
      settle100 = std::max(settle100, st.r.settle_ms);
      dip100 = std::max(dip100, st.r.dip_um);
    }
  }
  std::snprintf(b, sizeof b, "CM's 1 mm steps overshoot <= 1 %% (%.3f %%)", 100.0 * over1);
  add(over1 <= 0.01, b);
  std::snprintf(b, sizeof b,
                "CM's 100 nm steps overshoot <= 5 nm and settle within 300 ms (%.2f nm, %.1f ms)",
                over100 * 1e3, settle100);
  add(over100 <= 0.005 && settle100 <= 300.0, b);
  if (gate_jumps) {
    std::snprintf(b, sizeof b, "CM's 100 nm steps fall back <= 5 nm (smooth, Fig. 14) (%.2f nm)",
                  dip100 * 1e3);
    add(dip100 <= 0.005, b);
  }
  std::size_t missed = 0;
  std::printf("\nVerdict (the criteria of --sweep, docs/paper2.md):\n");
  for (const auto& [pass, what] : rows) {
    std::printf("  %s  %s\n", pass ? "pass" : "FAIL", what.c_str());
    missed += pass ? 0u : 1u;
  }
  if (missed == 0)
    std::printf("  verdict: pass (%zu criteria)\n", rows.size());
  else
    std::printf("  verdict: FAIL (%zu of %zu criteria missed): exit 1\n", missed, rows.size());
  return missed;
}

void write_json(const std::string& file, const Design& d, const Results& R, const Results& other,
                Friction fr) {
  host::Json j;
  j.begin_object();
  j.begin_object("design")
      .num("K_um_per_ms_A", d.K)
      .num("alpha_fit_per_ms", d.alpha_fit)
      .num("alpha_per_ms", d.params.nct.alpha)
      .num("kpu", d.kpu)
      .num("kp", d.params.pi.kp)
      .num("ki", d.params.pi.ki_per_s * 1e-3)
      .num("notch_hz", d.notch_hz)
      .num("d_micro_um", d.d_micro)
      .end_object();
  const auto dump = [&](const char* key, const Results& r) {
    j.begin_array(key);
    for (const auto& c : r.contours) {
      const bool sq = c.input == "C" || c.input == "D";
      j.begin_object()
          .str("input", c.input)
          .str("controller", name(c.ctrl))
          .num("max_x_um", c.c.max_x_um)
          .num("max_y_um", c.c.max_y_um);
      // squares have no radius: radial_um is null there and overshoot_um holds the trajectory overshoot
      j.num("radial_um", sq ? static_cast<double>(NAN) : c.c.radial_um);
      if (sq) j.num("overshoot_um", c.c.overshoot_um);
      j.num("paper_um", c.paper).end_object();
    }
    j.end_array();
  };
  const auto dump_steps = [&](const char* key, const Results& r) {
    j.begin_array(key);
    for (const auto& s : r.steps)
      j.begin_object()
          .num("size_um", s.size_um)
          .str("axis", s.x_axis ? "x" : "y")
          .str("controller", name(s.ctrl))
          .num("overshoot_um", s.r.overshoot_um)
          .num("settle_ms", s.r.settle_ms)
          .num("dip_um", s.r.dip_um)
          .end_object();
    j.end_array();
  };
  dump("contours", R);
  dump_steps("steps", R);
  j.str("friction", fr == Friction::lugre ? "lugre" : "coulomb");
  dump(fr == Friction::lugre ? "contours_coulomb" : "contours_lugre", other);
  dump_steps(fr == Friction::lugre ? "steps_coulomb" : "steps_lugre", other);
  j.end_object();
  host::write_or_exit("ptp_paper2", file, j.text());
  std::printf("JSON summary written to %s\n", file.c_str());
}

int usage(int rc) {
  std::printf(
      "usage: ptp_paper2 [--friction lugre|coulomb] [--config FILE] [--set key=value]... [--csv DIR] [--json "
      "FILE] [--quick] [--sweep] [--offsets] [--keys]\n"
      "  --friction M    plant friction for the main results (default lugre); the other model is reported "
      "too\n"
      "  --config FILE   the machine and the design choices as key = value lines (docs/machine.md);\n"
      "                  --set k=v for one\n"
      "  --csv DIR       CSV traces (and PNG plots with Debian's python3-matplotlib)\n"
      "  --json FILE     JSON summary\n"
      "  --quick         skip the 20 s circle at 0.1 Hz and the second friction model\n"
      "  --sweep         the whole procedure on plant variants of the machine (mass, friction, stiffness,\n"
      "                  loop rate): one robustness table (and sweep.csv + a plot with --csv)\n"
      "  --offsets       circle B and the 100 nm circle at places of the travel (0 .. +-1 m, the int32\n"
      "                  wrap of a 1 nm count), each scalar: the origin's figures (docs/blocks.md)\n"
      "  --keys          the design.* keys: unit, valid range, default, meaning (Markdown)\n");
  return rc;
}

/// Each step's status, confidence and message, as run_design reported them.
void print_steps(const Design& d) {
  for (const auto& r : d.steps)
    std::printf("  %-5s %-24s confidence %.2f  %s\n", r.step.c_str(), ptp::to_string(r.status), r.confidence,
                r.message.c_str());
  if (!d.failure.empty()) std::printf("  STOPPED at %s\n", d.failure.c_str());
}

/// The design procedure's outputs, steps I-IV, the check in motion and the PI-D baseline.
void print_design(const Design& d, const DesignChoices& dc, const char* frn) {
  std::printf("\nDesign procedure (Sec. 3.2) on the %s plant, loop %.0f Hz:\n", frn, d.machine.loop_hz);
  if (!d.failure.empty()) {
    print_steps(d);
    return;
  }
  std::printf(
      "  I   NCT from the free deceleration of the %s axis after a %.1f A / %.0f ms step: top speed %.1f "
      "mm/s, grid %.1f um,\n"
      "      chord m = alpha = %.0f 1/s near the origin; eq. 1 fit: K = %.1f (mm/s)/A, alpha_f = %.2f 1/s\n",
      dc.nct_from_y ? "Y" : "X", dc.step_current, dc.step_ms, d.params.nct.rate[kNct - 1],
      d.params.nct.spacing, dc.chord_slope * 1e3, d.K, d.alpha_fit * 1e3);
  std::printf(
      "  II  ultimate proportional gain K_Pu = %.2f A/(mm/s): P-only bisection on the simulated axes, X %.2f "
      "/ %.2f and\n"
      "      Y %.2f / %.2f for a 20 um / 0.1 um (micro-dynamic range) step; one set serves both axes: the "
      "smallest\n",
      d.kpu, d.kpu_x[0], d.kpu_x[1], d.kpu_y[0], d.kpu_y[1]);
  std::printf(
      "  III eq. 3 with zeta %.2f and KP = K_Pu/%.2f: KP = %.3f A/(mm/s), KI = %.2f A/(mm/s ms), wn = %.2f "
      "1/ms; eq. 5 %s\n",
      dc.zeta, d.margin, d.params.pi.kp, d.params.pi.ki_per_s * 1e-3,
      d.params.pi.kp * dc.chord_slope * d.K / (2 * dc.zeta),
      ptp::is_ok(ptp::design::pi_gains_from_kpu(d.K, dc.chord_slope, dc.zeta, d.kpu, d.margin).status)
          ? "holds"
          : "FAILS");
  if (d.params.use_notch)
    std::printf(
        "  IV  notch at %.1f Hz (the nut's deflection after the X open-loop step: %.1f Hz by zero crossings, "
        "%.1f Hz by\n      the spectrum; model %.1f Hz), d_micro = %.3f um, zeta_notch %.1f, on only with "
        "the reference at rest\n",
        d.notch_hz, d.mode.crossings_hz, d.mode.spectral_hz, d.machine.axis(true).nut_mode_hz(), d.d_micro,
        dc.zeta_notch);
  else
    std::printf("  IV  no nut mode in the X open-loop step's deflection (its swing %.4f um): no notch\n",
                d.mode.amplitude);
  std::printf(
      "  PI-D baseline (Fig. 7), scaled by (J + M r^2) / Km x %.3f: KP %.0f A/mm, KI %.4g A/(mm s), KD %.3g "
      "A "
      "s/mm (derivative on the motor side)\n",
      d.pid_scale, d.pid.kp * 1e3, d.pid.ki_per_s * 1e3, d.pid.kd);
  std::printf("  step reports:\n");
  print_steps(d);
}

/// CSV traces for the plots (tools/plot_paper2.py), and the PNGs when matplotlib is there.
void write_csv(const std::string& csv_dir, const Results& R) {
  const std::filesystem::path dir = csv_dir;
  for (const auto& [n, tr] : R.traces) {
    std::vector<double> ex, ey;
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      ex.push_back(tr.xr[k] - tr.x[k]);
      ey.push_back(tr.yr[k] - tr.y[k]);
    }
    host::Csv()
        .col("t_ms", tr.t)
        .col("xr_um", tr.xr)
        .col("x_um", tr.x)
        .col("ex_um", ex)
        .col("yr_um", tr.yr)
        .col("y_um", tr.y)
        .col("ey_um", ey)
        .col("ux_A", tr.ux)
        .col("uy_A", tr.uy)
        .write(dir / (n + ".csv"));
  }
  std::printf("\nCSV traces written to %s\n", csv_dir.c_str());
  host::run_plot_script("ptp_paper2", PTP_SOURCE_DIR, "plot_paper2.py", csv_dir);
}

int run_sweep(const Machine& m, const DesignChoices& dc, const std::string& csv_dir) {
  const std::vector<Variant> variants = {{"nominal"},
                                         {"mass x1.5", 1.5},
                                         {"mass x0.7", 0.7},
                                         {"friction x2", 1, 2},
                                         {"friction x0.5", 1, 0.5},
                                         {"nut stiffness x0.5", 1, 1, 0.5},
                                         {"loop x2 (10 kHz)", 1, 1, 1, 2}};
  std::printf(
      "ptp_paper2 --sweep: the design procedure (steps I-IV and the check in motion) on %zu variants "
      "of the machine\n  (both axes scaled; loop %.0f Hz, u_s %.1f A)\n",
      variants.size(), m.loop_hz, dc.u_s);
  std::vector<SweepRow> rows;
  const auto secs = host::run_with_progress(
      variants.size(),
      [&](std::size_t i) {
        rows.push_back(sweep_one(m, dc, variants[i]));
        return rows.back().fails.empty();
      },
      [&](std::size_t i) { return variants[i].name; });
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].seconds = secs[i];
  std::printf("\n  %-20s | %7s %7s %5s | %6s %6s %5s | %8s %6s | %7s %6s | %7s %6s | %8s %7s %8s | %s\n",
              "variant", "mode Hz", "notch", "conf", "K_Pu", "KP", "KP/", "5mm CM", "cv/CM", "A CM", "PID/CM",
              "B CM", "PID/CM", "100nm ov", "settle", "fall", "result");
  std::printf("  %-20s | %7s %7s %5s | %6s %6s %5s | %8s %6s | %7s %6s | %7s %6s | %8s %7s %8s |\n", "", "",
              "", "", "", "", "K_Pu", "um", "", "um", "", "nm", "", "nm (X)", "ms", "nm");
  for (const auto& r : rows) {
    if (!r.d.failure.empty()) {
      std::printf("  %-20s | %7.1f  stopped: %s\n", r.name.c_str(), r.mode_hz, r.d.failure.c_str());
      continue;
    }
    std::printf(
        "  %-20s | %7.1f %7.1f %5.2f | %6.2f %6.3f %5.2f | %8.3f %6.0f | %7.3f %6.1f | %7.1f %6.1f | %8.2f "
        "%7.1f "
        "%8.2f | %s\n",
        r.name.c_str(), r.mode_hz, r.d.notch_hz, r.d.mode.confidence, r.d.kpu, r.d.params.pi.kp, r.d.margin,
        r.circle_cm, r.circle_conv / r.circle_cm, r.a_cm, r.a_pid / r.a_cm, r.b_cm * 1e3, r.b_pid / r.b_cm,
        std::max(r.s100x.overshoot_um, r.s100y.overshoot_um) * 1e3,
        std::max(r.s100x.settle_ms, r.s100y.settle_ms), std::max(r.s100x.dip_um, r.s100y.dip_um) * 1e3,
        r.fails.empty() ? "pass" : "FAIL");
  }
  const std::size_t failed = host::print_failures(rows);
  std::printf(
      "  criteria: notch within 3 %% of the model's nut mode; conventional / CM >= 50 on the 5 mm "
      "circle;\n  PI-D / CM >= 2 on A and B (PI-D scaled by the stated rule); 1 mm steps within 1 %%; "
      "100 nm steps within 5 %%, settled by 300 ms\n  and smooth (no fall back beyond 5 nm, the larger of X "
      "and Y)\n");
  std::printf("  %zu of %zu variants pass\n", rows.size() - failed, rows.size());
  if (!csv_dir.empty()) {
    std::ostringstream o;  // written whole and checked below
    o << "variant,mode_hz,notch_hz,kpu,kp,circle_cm_um,circle_conv_um,a_cm_um,a_pid_um,b_cm_um,b_pid_um,"
         "step100_overshoot_nm,step100_dip_nm,pass\n";
    for (const auto& r : rows)
      o << '"' << r.name << "\"," << r.mode_hz << ',' << r.d.notch_hz << ',' << r.d.kpu << ','
        << r.d.params.pi.kp << ',' << r.circle_cm << ',' << r.circle_conv << ',' << r.a_cm << ',' << r.a_pid
        << ',' << r.b_cm << ',' << r.b_pid << ','
        << std::max(r.s100x.overshoot_um, r.s100y.overshoot_um) * 1e3 << ','
        << std::max(r.s100x.dip_um, r.s100y.dip_um) * 1e3 << ',' << (r.fails.empty() ? 1 : 0) << "\n";
    host::write_or_exit("ptp_paper2", std::filesystem::path(csv_dir) / "sweep.csv", o.str());
    std::printf("\nsweep table written to %s/sweep.csv\n", csv_dir.c_str());
    host::run_plot_script("ptp_paper2", PTP_SOURCE_DIR, "plot_sweep.py", csv_dir);
  }
  return failed == 0 ? 0 : 1;
}

template <class T>
int print_offsets_of(const Design& d, const char* name) {
  const auto at0 = circles_at<T>(d, 0.0, 0.0);
  int differ = 0;
  const auto row = [&](const char* kind, double mm, const CircleFigures<T>& r, const CircleFigures<T>* ref) {
    const bool same = ref == nullptr || r.ux == ref->ux;
    if (!same) ++differ;
    std::printf(
        "  %-7s %-16s %9.1f mm | circle B radial %5.1f nm, max|ey| %5.1f nm | 100 nm circle radial %4.1f nm, "
        "max|ey| %4.1f nm | %s\n",
        name, kind, mm, r.b_nm, r.b_ey_nm, r.c_nm, r.c_ey_nm,
        ref == nullptr ? ""
        : same         ? "= origin, bit for bit"
                       : "DIFFERS");
  };
  row("counts", 0.0, at0, nullptr);
  for (const double o : {0.033, 0.1, -0.1, 0.3, 1.0, -1.0}) {
    const auto r = circles_at<T>(d, o, 0.0);
    row("counts", o * 1e3, r, &at0);
  }
  // a 1 nm laser, its count 0.5 um below the int32 wrap (2^31 nm): the circles cross it
  const auto nm0 = circles_at<T>(d, 0.0, 0.0, 1e-9);
  row("counts, 1 nm laser", 0.0, nm0, nullptr);
  row("counts, 1 nm laser", 2147.483648 - 0.5e-3, circles_at<T>(d, 2.147483648 - 0.5e-6, 0.0, 1e-9), &nm0);
  for (const double m : {0.033, 0.3, -0.3, 1.0})
    row("table", m * 1e3, circles_at<T>(d, 0.0, m * 1e6), nullptr);
  return differ;
}
int print_offsets(const Machine& m, const DesignChoices& dc) {
  const Design d = run_design(m, dc);
  if (!d.failure.empty()) {
    std::fprintf(stderr, "ptp_paper2: the design procedure stopped: %s\n", d.failure.c_str());
    return 3;
  }
  std::printf(
      "CM-NCTF on circle B and the 100 nm circle at places of the travel. 'counts': the sensors' counts at\n"
      "the axes' zero move, the physics do not; 'table': the circles centred there, the tables at that "
      "place\n");
  const int differ = print_offsets_of<Q16>(d, "Q15.16") + print_offsets_of<float>(d, "float") +
                     print_offsets_of<double>(d, "double");
  std::printf("%s\n", differ == 0 ? "every place of the travel: the origin's currents, bit for bit"
                                  : "FAILED: a place of the travel gives another result");
  return differ == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  host::DemoArgs args;
  Friction fr = Friction::lugre;
  bool sweep = false, offsets = false, print_keys = false;
  const int rc = host::parse_demo_args(
      "ptp_paper2", argc, argv, args,
      [&](const std::string& a, auto next, std::string& err) {
        if (a == "--keys") return print_keys = true;
        if (a == "--sweep") {
          sweep = true;
          return true;
        }
        if (a == "--offsets") return offsets = true;
        if (a != "--friction") return false;
        const std::string m = next();
        if (m == "lugre")
          fr = Friction::lugre;
        else if (m == "coulomb")
          fr = Friction::coulomb;
        else
          err = "--friction takes lugre or coulomb, not '" + m + "'";
        return err.empty();
      },
      [] { (void)usage(0); });
  if (rc >= 0) return rc;
  if (print_keys) {  // the design.* keys' table of docs/paper2.md, from DesignChoices' field list
    std::ostringstream out;
    host::field_rows<DesignChoices>(out, "design");
    std::fputs(out.str().c_str(), stdout);
    return 0;
  }
  host::ParamSet& ps = args.params;
  const bool quick = args.quick;
  const std::string& csv_dir = args.csv_dir;
  const std::string& json_file = args.json_file;
  Machine machine;
  if (std::string err; !read_machine(ps, fr, machine, err)) {
    std::fprintf(stderr, "ptp_paper2: %s\n", err.c_str());
    return 2;
  }
  DesignChoices dc;
  if (!read_design_choices(ps, machine, dc)) return 2;
  // pi.* and notch.* override what the design procedure chose (the field names of
  // PiFreezeParams and ConditionalNotchParams); their sample rate is the loop's.
  host::FieldKeys<ptp::PiFreezeParams> pi_keys("pi", {"sample_rate_hz"});
  host::FieldKeys<ptp::ConditionalNotchParams> notch_keys("notch", {"sample_rate_hz"});
  if (std::string err; !pi_keys.read(ps, err) || !notch_keys.read(ps, err)) {
    std::fprintf(stderr, "ptp_paper2: %s\n", err.c_str());
    return 2;
  }
  {  // a nut mode the user knows: step IV takes it (and sizes d_micro from the step's swing)
    ptp::ConditionalNotchParams given{};
    notch_keys.apply(given);
    for (const auto& k : notch_keys.given())
      if (k == "notch.freq_hz") dc.notch_hz = given.freq_hz;
  }
  if (const auto unknown = ps.unused(); !unknown.empty()) {  // a typo must not run the nominal plant
    for (const auto& u : unknown) std::fprintf(stderr, "ptp_paper2: unknown parameter %s\n", u.c_str());
    std::fprintf(stderr, "ptp_paper2: the keys are listed in docs/machine.md and docs/paper2.md\n");
    return 2;
  }
  if (sweep) return run_sweep(machine, dc, csv_dir);
  if (offsets) return print_offsets(machine, dc);

  std::printf(
      "ptp_paper2: Sato & Maeda on the simulated XY ball-screw table (Table 1 X and Y axes unless --set, "
      "%.0f "
      "Hz, u_s %.1f A);\n"
      "  one controller parameter set for both axes; the notch on X only\n",
      machine.loop_hz, dc.u_s);
  const Friction other = fr == Friction::lugre ? Friction::coulomb : Friction::lugre;
  const char* frn = fr == Friction::lugre ? "LuGre (0.1 um pre-sliding)" : "Coulomb stick-slip";
  const char* frn2 = other == Friction::lugre ? "LuGre (0.1 um pre-sliding)" : "Coulomb stick-slip";
  const auto designed = [&](const Machine& m, Design& d, const char* label) {
    d = run_design(m, dc);
    if (!d.failure.empty()) {
      print_design(d, dc, label);
      std::fprintf(stderr, "ptp_paper2: the design procedure stopped: %s\n", d.failure.c_str());
      return false;
    }
    pi_keys.apply(d.params.pi);
    notch_keys.apply(d.params.notch);
    for (const ptp::ErrorInfo& e : {ptp::check_fields(d.params.pi), ptp::check_fields(d.params.notch)}) {
      if (!ptp::is_error(e.status)) continue;
      std::fprintf(stderr, "ptp_paper2: %s.%s: %s (see docs/blocks.md)\n", e.where, e.field,
                   ptp::to_string(e.status));
      return false;
    }
    return true;
  };
  Design d;
  if (!designed(machine, d, frn)) return 3;
  print_design(d, dc, frn);
  for (const auto& keys : {pi_keys.given(), notch_keys.given()})
    for (const auto& k : keys) std::printf("  --set %s overrides the designed value\n", k.c_str());
  const Results R = run_all(d, quick, !csv_dir.empty());
  print_results(R, frn);
  Results O;
  if (!quick) {
    // the other friction model on the same machine (its Coulomb level and pre-sliding distance)
    Machine m2 = machine;
    for (auto* p : {&m2.x, &m2.y}) {
      if (other == Friction::coulomb)
        p->set_coulomb(p->friction.coulomb);
      else
        p->set_lugre(p->friction.coulomb, 0.1e-6);  // Table 1's pre-sliding (a Coulomb axis has none)
    }
    Design d2;
    if (!designed(m2, d2, frn2)) return 3;
    O = run_all(d2, false, false);
    print_results(O, frn2);
  }
  if (!csv_dir.empty()) write_csv(csv_dir, R);
  if (!json_file.empty()) write_json(json_file, d, R, O, fr);
  // one verdict per run, on the machine as given: 0 pass, 1 a criterion missed, 2 bad input,
  // 3 the design procedure stopped
  return print_verdict(d, R, dc.gate_jumps) == 0 ? 0 : 1;
}
