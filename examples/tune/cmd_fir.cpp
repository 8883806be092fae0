// SPDX-License-Identifier: MIT
// ptp_tune fir: one logged ILC cycle -> the FIR's coefficients (paper 1, eq. 15), eq. 16, and the
// SSD-vs-n2 table (Table 2); with --validate, n1 and n2 chosen on a held-out move.
#include <cmath>
#include <cstdint>
#include <string>

#include "command.hpp"
#include "tune_lib.hpp"

namespace tune {
namespace {

std::string weights(const FirResult& r) { return join(r.w); }

void header(const FirResult& r, Header& h) {
  const int n1 = r.n1;
  const std::string taps = std::to_string(n1 + static_cast<int>(r.n2)), w = weights(r);
  h.line("#include <ptp/paper1/fir.hpp>\n")
      .line("// eq. 13 coefficients w_1..w_{n1+n2} after eq. 16 (sum = 0): ptp::FirParams<" + taps +
            ">{.w = kFirW...}");
  h.line("inline constexpr int kFirN1 = " + std::to_string(n1) + ", kFirN2 = " + std::to_string(r.n2) + ";");
  h.line("inline constexpr double kFirW[] = {" + w + "};");
  h.line("// the block's parameters: set_params(kFir), or at compile time (ptp/core/compile_time.hpp)")
      .line("//   constinit auto g_fir = ptp::make_configured<ptp::Fir<T, kFirN1, kFirN2>>(kFir);");
  // in Q15: representable, and the narrow register's bound (the test set_params makes)
  double l1 = 0.0;
  std::uint64_t raw_l1 = 0;
  bool q15 = true;
  for (const double wi : r.w) {
    l1 += std::fabs(wi);
    q15 = q15 && ptp::representable<ptp::q15>(wi);
    const auto raw = ptp::from_double<ptp::q15>(wi).raw();
    raw_l1 += static_cast<std::uint64_t>(raw < 0 ? -raw : raw);
  }
  h.line(
      "// sum |w| = " + fmt(l1) +
      (!q15 ? ": a weight Q15 cannot hold (beyond +-1, or rounding to 0), so a Q15 Fir refuses them"
              " (out_of_range); use Q15.16 or float"
       : ptp::narrow_fits<ptp::q15>(raw_l1)
           ? ": in Q15 ptp::Fir<q15, kFirN1, kFirN2, ptp::FirSum::narrow> takes these weights (sum |w| < 2:"
             " no test per step; docs/fixed_point.md)"
           : ": in Q15 keep the default FirSum::by_weights (sum |w| >= 2: the wide sum)"));
  h.line("inline constexpr ptp::FirParams<" + taps + "> kFir{.w = {" + w + "}};");
}

std::string report(const FirResult& r, const std::string& validation) {
  std::string s;
  if (r.validated) {
    s += "| n1 | n2 | SSD on the fitted cycle (eq. 15) | held-out SSD (eq. 16, " + validation +
         ") |\n| --- | --- | --- | --- |\n";
    for (const auto& row : r.rows)
      s += "| " + std::to_string(row.n1) + " | " + std::to_string(row.n2) + " | " + fmt(row.ssd) + " | " +
           fmt(row.held_out) + " |\n";
    return s + "\nChosen by the held-out SSD: n1 = " + std::to_string(r.n1) +
           ", n2 = " + std::to_string(r.n2) + "; coefficients after eq. 16: " + weights(r) + "\n";
  }
  s += "| n2 | SSD (eq. 15) |\n| --- | --- |\n";
  for (const auto& [n2, ssd] : r.ssd) s += "| " + std::to_string(n2) + " | " + fmt(ssd) + " |\n";
  return s + "\nChosen n2 = " + std::to_string(r.n2) + "; coefficients after eq. 16: " + weights(r) + "\n";
}

std::string plot(const FirResult& r) {
  std::string s;
  if (r.validated) {
    s = "n1,n2,ssd,held_out\n";
    for (const auto& row : r.rows)
      s += std::to_string(row.n1) + "," + std::to_string(row.n2) + "," + fmt(row.ssd) + "," +
           fmt(row.held_out) + "\n";
  } else {
    s = "n2,ssd\n";
    for (const auto& [n2, ssd] : r.ssd) s += std::to_string(n2) + "," + fmt(ssd) + "\n";
  }
  return s;
}

void run(Run& run) {
  const Options& o = run.opt;
  Table vt;
  const bool validate = o.has("validate");
  if (std::string err; validate && !read_csv(o.str("validate"), {"xr", "vhat"}, vt, err))
    throw Stop{2, o.str("validate") + ": " + err};
  const int n1 = static_cast<int>(o.whole("n1", 3, 1, 64)),
            n2max = static_cast<int>(o.whole("n2max", 6, 0, 64));
  const int n2 = static_cast<int>(o.whole("n2", -1, -1, 64));
  const long from = o.whole("from", 0, 0, 100000000), to = o.whole("to", -1, -1, 100000000);
  const long val_from = o.whole("val-from", 0, 0, 100000000), val_to = o.whole("val-to", -1, -1, 100000000);
  const auto r = tune_fir(run.table, n1, n2max, n2, from, to, validate ? &vt : nullptr, val_from, val_to,
                          static_cast<int>(o.whole("n1max", 0, 0, 64)));
  if (!r.error.empty()) throw Stop{2, run.in + ": " + r.error};
  for (const double w : r.w)
    if (!(std::fabs(w) <= ptp::max_coefficient)) throw untrusted_value("FIR weight", w, w);
  header(r, run.out.header);
  run.out.report += report(r, o.str("validate"));
  run.out.plot = plot(r);
}

}  // namespace

const Command& fir_command() {
  static const Command c{
      "fir",
      "ptp_tune fir: one logged ILC cycle -> FIR coefficients (eq. 15), eq. 16, and the SSD-vs-n2 table "
      "(Table "
      "2)\n"
      "  --in FILE     columns xr, vhat (reference and learned signal of one cycle, one row per sample)\n"
      "  --n1 N (3)  --n2max N (6)  --n2 N (default: the n2 of least SSD)  --from K --to K (fit window, "
      "samples)\n"
      "  --validate FILE   another move's learned cycle (xr, vhat): n1 in [n1, n1max] and n2 in [0, n2max]\n"
      "                chosen by the SSD on it (held out of the fit);  --n1max N (n1)  --val-from K --val-to "
      "K",
      {"n1", "n2max", "n2", "from", "to", "validate", "n1max", "val-from", "val-to"},
      {"xr", "vhat"},
      run};
  return c;
}

}  // namespace tune
