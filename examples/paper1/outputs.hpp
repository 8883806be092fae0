// SPDX-License-Identifier: MIT
// ptp_paper1's files: the CSV traces and tables for the plots (tools/plot_paper1.py) and the JSON
// summary (docs/paper1_results.md), from the experiments' results.
#pragma once

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "../common/host_io.hpp"
#include "experiments.hpp"

namespace paper1 {

inline void write_trace(const std::filesystem::path& dir, const char* name, const Trace& tr) {
  std::vector<double> xr_um, x_um, e_um;
  for (std::size_t i = 0; i < tr.x.size(); ++i) {
    xr_um.push_back(tr.xr[i] * 1e6);
    x_um.push_back(tr.x[i] * 1e6);
    e_um.push_back(tr.e[i] * 1e6);
  }
  host::Csv csv;
  csv.col("t_s", tr.t)
      .col("xr_um", xr_um)
      .col("x_um", x_um)
      .col("e_um", e_um)
      .col("u_fb_U", tr.u_fb)
      .col("u_ff_U", tr.u_ff)
      .col("u_smc_U", tr.u_smc);
  if (!csv.write(dir / (std::string(name) + ".csv"))) std::fprintf(stderr, "cannot write %s.csv\n", name);
}

inline void json_metrics(host::Json& j, const char* key, const Metrics& m) {
  j.begin_object(key)
      .num("overshoot_um", m.overshoot_um)
      .num("settle_ms", m.settle_ms)
      .num("max_err_um", m.max_err_um)
      .end_object();
}

/// CSV traces and tables for the plots (tools/plot_paper1.py), and the PNGs when matplotlib is there.
inline void write_csv(const std::string& csv_dir, const IlcTables& il, const Table2& tb, const FirCases& f) {
  const std::filesystem::path dir = csv_dir;
  const auto& ours = il.ours;
  const auto& paper_ilc = il.paper_ilc;
  const Trace& p_only = ours.kept.front();
  const auto& xr_w = tb.xr_w;
  const auto& fit_paper = f.fit_paper;
  write_trace(dir, "p_only", p_only);
  write_trace(dir, "ilc_cycle10", ours.kept[1]);
  write_trace(dir, "ilc_cycle40", ours.kept[2]);
  write_trace(dir, "fir_smc_base", f.base_ours.trace);
  write_trace(dir, "fir_smc_base_paper", f.base_paper.trace);
  write_trace(dir, "case1", f.r1.trace);
  write_trace(dir, "case2", f.r2.trace);
  write_trace(dir, "case3a", f.r3a.trace);
  write_trace(dir, "case3b", f.r3b.trace);
  write_trace(dir, "case4", f.r4.trace);
  std::vector<double> cyc, o1, t1, e1, o2, t2, e2;
  for (std::size_t c = 0; c < ours.cycles.size(); ++c) {
    cyc.push_back(static_cast<double>(c + 1));
    o1.push_back(ours.cycles[c].overshoot_um);
    t1.push_back(ours.cycles[c].settle_ms);
    e1.push_back(ours.cycles[c].max_err_um);
    const auto& b = paper_ilc.cycles[std::min(c, paper_ilc.cycles.size() - 1)];
    o2.push_back(b.overshoot_um);
    t2.push_back(b.settle_ms);
    e2.push_back(b.max_err_um);
  }
  host::Csv()
      .col("cycle", cyc)
      .col("ours_over_um", o1)
      .col("ours_settle_ms", t1)
      .col("ours_max_um", e1)
      .col("paper_gains_over_um", o2)
      .col("paper_gains_settle_ms", t2)
      .col("paper_gains_max_um", e2)
      .write(dir / "ilc_cycles.csv");
  std::vector<double> pssd(kPaperSsd, kPaperSsd + 7);
  host::Csv()
      .col("n2", tb.n2s)
      .col("paper", pssd)
      .col("ours_eq15", tb.ssd_fit)
      .col("ours_eq16", tb.ssd_eq16)
      .col("ours_held_out", tb.ssd_held_out)
      .write(dir / "fir_sweep.csv");
  // Fig. 6(a): the ILC signal and the FIR outputs for n2 = 0 and 4
  std::vector<double> t, v, f0, f4;
  const auto f0c = fit_position_fir_window<3, 0>(xr_w, tb.v_w, tb.k1, tb.kl, true).coeffs;
  for (std::size_t k = 0; k < ours.vhat_units.size(); ++k) {
    t.push_back(static_cast<double>(k) * p_only.period);
    v.push_back(ours.vhat_units[k]);
    double a = 0, b = 0;
    for (std::size_t i = 0; i < 3; ++i)
      a += f0c[i] * xr_at(xr_w, static_cast<long>(k) - 2 + static_cast<long>(i));
    for (std::size_t i = 0; i < 7; ++i)
      b += fit_paper.coeffs[i] * xr_at(xr_w, static_cast<long>(k) - 2 + static_cast<long>(i));
    f0.push_back(a);
    f4.push_back(b);
  }
  host::Csv()
      .col("t_s", t)
      .col("ilc_U", v)
      .col("fir_n2_0_U", f0)
      .col("fir_n2_4_U", f4)
      .write(dir / "fir_signals.csv");
  std::printf("\nCSV traces written to %s\n", csv_dir.c_str());
  // PNG plots: Debian's python3 with matplotlib, when present (the library itself needs neither)
  host::run_plot_script("ptp_paper1", PTP_SOURCE_DIR, "plot_paper1.py", csv_dir);
}

/// The JSON summary (docs/paper1_results.md shows it).
inline void write_json(const std::string& json_file, const Setup& s, const IlcTables& il, const Table2& t,
                       const FirCases& f, const ScalarRuns& sr) {
  const auto& ours = il.ours;
  const auto& paper_ilc = il.paper_ilc;
  const Metrics& m1 = ours.cycles.front();
  host::Json j;
  j.begin_object();
  j.begin_object("p_only")
      .num("overshoot_um", m1.overshoot_um)
      .num("settle_ms", m1.settle_ms)
      .num("max_err_um", m1.max_err_um)
      .num("lag_ms", ours.lag_ms)
      .num("ringing_period_ms", il.ring)
      .num("steady_um", m1.steady_um)
      .end_object();
  for (const auto& [key, cycles] :
       {std::pair{"ilc", &ours.cycles}, std::pair{"ilc_paper_gains", &paper_ilc.cycles}}) {
    j.begin_array(key);
    for (std::size_t c = 0; c < cycles->size(); ++c)
      j.begin_object()
          .num("cycle", static_cast<double>(c + 1))
          .num("overshoot_um", (*cycles)[c].overshoot_um)
          .num("settle_ms", (*cycles)[c].settle_ms)
          .num("max_err_um", (*cycles)[c].max_err_um)
          .end_object();
    j.end_array();
  }
  j.begin_array("fir_sweep");
  for (int i = 0; i < 7; ++i)
    j.begin_object()
        .num("n2", i)
        .num("ssd", t.ssd_fit[static_cast<std::size_t>(i)] * 1e5)
        .num("ssd_eq16", t.ssd_eq16[static_cast<std::size_t>(i)] * 1e5)
        .num("ssd_held_out", t.ssd_held_out[static_cast<std::size_t>(i)] * 1e5)
        .num("paper_ssd", kPaperSsd[i] * 1e5)
        .end_object();
  j.end_array();
  json_metrics(j, "fir_smc", f.base_ours.m);
  json_metrics(j, "fir_smc_paper", f.base_paper.m);
  j.begin_object("cases");
  json_metrics(j, "1", f.r1.m);
  json_metrics(j, "2", f.r2.m);
  json_metrics(j, "3a", f.r3a.m);
  json_metrics(j, "3b", f.r3b.m);
  json_metrics(j, "4", f.r4.m);
  j.end_object();
  j.begin_object("scalar_types");
  json_metrics(j, "ilc10_double", sr.ilc_d.cycles.back());
  json_metrics(j, "ilc10_float", sr.ilc_f.cycles.back());
  json_metrics(j, "ilc10_q15_16", sr.ilc_q.cycles.back());
  json_metrics(j, "fir_smc_float", sr.fir_f.m);
  json_metrics(j, "fir_smc_q15_16", sr.fir_q.m);
  j.end_object();
  j.num("seeds", s.seeds);
  j.end_object();
  host::write_or_exit("ptp_paper1", json_file, j.text());
  std::printf("JSON summary written to %s\n", json_file.c_str());
}
}  // namespace paper1
