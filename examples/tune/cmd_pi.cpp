// SPDX-License-Identifier: MIT
// ptp_tune pi: a proportional-gain sweep -> the ultimate gain -> PI gains with eq. 5's check
// (paper 2, Sec. 3.2 steps II-III).
#include <string>

#include "command.hpp"
#include "tune_lib.hpp"

namespace tune {
namespace {

void header(const PiResult& r, Header& h) {
  h.line("// PI gains (eq. 3), controller units um, ms, A; eq. 5 holds.");
  h.num("kPiKp", r.gains.kp)
      .num("kPiKi", r.gains.ki)
      .num("kPiKpu", r.kpu, "ultimate proportional gain")
      .num("kPiZeta", r.gains.zeta)
      .num("kPiWn", r.gains.wn, "1/ms");
}

std::string report(const PiResult& r) {
  std::string s;
  if (r.runs.size() > 1) {
    s += "| run | gains tried | K_Pu |\n| --- | --- | --- |\n";
    for (const auto& run : r.runs)
      s += "| " + fmt(run.run) + " | " + std::to_string(run.gains) + " | " + fmt(run.kpu) + " |\n";
    s += "\nThe smallest K_Pu counts (one parameter set for every run).\n\n";
  }
  return s + "| result | value |\n| --- | --- |\n| K_Pu | " + fmt(r.kpu) + " |\n| KP | " + fmt(r.gains.kp) +
         " |\n| KI | " + fmt(r.gains.ki) + " |\n| zeta, wn | " + fmt(r.gains.zeta) + ", " + fmt(r.gains.wn) +
         " 1/ms |\n| eq. 5 | holds (KP < K_Pu) |\n";
}

std::string plot(const Table& t) {
  std::string s = "kp,current_pp_A\n";
  for (std::size_t i = 0; i < t.rows(); ++i)
    s += fmt(t.col("kp")[i]) + "," + fmt(t.col("current_pp_A")[i]) + "\n";
  return s;
}

void run(Run& run) {
  const Options& o = run.opt;
  // read in the order the usage names them, so a run missing several names the first
  const double K = o.ranged("K", 0, 1e-9, 1e9, false, true),
               alpha = o.ranged("alpha", 0, 1e-6, 1e6, false, true);
  const double us = o.ranged("us", 0, 1e-6, 1e6, false, true), zeta = o.ranged("zeta", 2.0, 1e-3, 100.0);
  const auto r = tune_pi(run.table, K, alpha, zeta, o.ranged("margin", 4.0, 1.0, 1e3), us);
  if (!r.error.empty()) throw Stop{2, run.in + ": " + r.error};
  if (!(r.gains.kp > 0.0 && r.gains.kp <= ptp::max_coefficient) ||
      !(r.gains.ki >= 0.0 && r.gains.ki <= ptp::max_coefficient))
    throw untrusted_value("PI gains kp, ki", r.gains.kp, r.gains.ki);
  header(r, run.out.header);
  run.out.report += report(r);
  run.out.plot = plot(run.table);
}

}  // namespace

const Command& pi_command() {
  static const Command c{
      "pi",
      "ptp_tune pi: proportional-gain sweep -> ultimate gain -> PI gains with the eq. 5 check (II-III)\n"
      "  --in FILE     columns kp, current_pp_A (current peak-to-peak once settled, P-only NCTF, one row per "
      "kp)\n"
      "                and optionally run (several sweeps, e.g. per axis and range: the smallest K_Pu "
      "counts)\n"
      "  --K K --alpha A   from ptp_tune nct ((um/ms)/A and 1/s);  --us A   current limit u_s (oscillation: "
      "pp "
      "> u_s/2)\n"
      "  --zeta Z (2)  --margin M (4): KP = K_Pu / M",
      {"K", "alpha", "us", "zeta", "margin"},
      {"kp", "current_pp_A"},
      run};
  return c;
}

}  // namespace tune
