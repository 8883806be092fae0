// SPDX-License-Identifier: MIT
// ptp_frf_check: the models of the board's virtual plants (examples/firmware/board/virtual_axis.hpp)
// in the board's units, for ctest firmware.board_frf (tests/firmware/board_frf.cmake):
//   ptp_frf_check model stage OUT.csv
//       the stage's exact FRF (what its simulator does, sim::linear_stage_frf_simulated) in counts
//       per DAC code, 0.5 Hz to 499.5 Hz in 0.5 Hz steps: the "exact FRF" ptp_tune ilc designs from
//   ptp_frf_check compare PLANT FRF.csv F_LO F_HI|mode
//       every trusted point of a measured FRF (ptp_tune frf's table) from F_LO to F_HI Hz (or to the
//       nut mode) against the plant's model: within 1 dB and 5 degrees, and at least 90 % of the
//       band's points trusted; prints each point and a summary, exit 0 when both hold, else 1
//   ptp_frf_check mode PLANT
//       the plant's nut mode, Hz (BallScrewParams::nut_mode_hz)
// PLANT: stage (counts per DAC code), screw, screw_soft (the nut x0.1), screw_heavy (the table x5)
// (laser counts per uA). Exit 2 for bad arguments or an unreadable table.
#include <ptp/sim/frf.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../examples/firmware/board/virtual_axis.hpp"

namespace {

constexpr double kPi = 3.141592653589793;

struct Plant {
  bool stage{false};
  ptp::sim::BallScrewParams screw{};
};

bool plant(const std::string& name, Plant& p) {
  p.screw = ptp::sim::BallScrewParams::x_axis();
  if (name == "stage")
    p.stage = true;
  else if (name == "screw_soft")
    p.screw.stiffness *= 0.1;
  else if (name == "screw_heavy")
    p.screw.table_mass *= 5.0;
  else if (name != "screw")
    return false;
  return true;
}

/// The model in the board's units: counts per DAC code, or laser counts per uA.
ptp::design::FrfPoint model(const Plant& p, double f, bool continuous = false) {
  if (p.stage) {
    const auto s = board::VirtualStage::params();
    auto g =
        continuous ? ptp::sim::linear_stage_frf_sampled(s, f) : ptp::sim::linear_stage_frf_simulated(s, f);
    g.magnitude *= board::VirtualStage::command_unit / board::VirtualStage::count_m;
    return g;
  }
  auto g = ptp::sim::ball_screw_frf_sampled(p.screw, f);
  g.magnitude *= 1e-6 / board::VirtualAxis::laser_count_m;
  return g;
}

int usage() {
  std::fprintf(
      stderr,
      "usage: ptp_frf_check model stage OUT.csv | compare PLANT FRF.csv F_LO F_HI|mode | mode PLANT\n");
  return 2;
}

struct Row {
  double f, magnitude, phase, coherence;
  bool trusted;
};

bool read_frf(const std::string& path, std::vector<Row>& rows) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line) ||
      line.rfind("freq_hz,magnitude,phase_rad,coherence,magnitude_error,trusted", 0) != 0)
    return false;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::vector<double> v;
    for (std::string cell; std::getline(s, cell, ',');) v.push_back(std::strtod(cell.c_str(), nullptr));
    if (v.size() != 6) return false;
    rows.push_back({v[0], v[1], v[2], v[3], v[5] > 0.5});
  }
  return !rows.empty();
}

double deg(double a, double b) { return std::remainder(a - b, 2.0 * kPi) * 180.0 / kPi; }

int compare(const Plant& p, const std::string& name, const std::string& path, double lo, double hi) {
  std::vector<Row> rows;
  if (!read_frf(path, rows)) {
    std::fprintf(stderr, "ptp_frf_check: %s is not a table of ptp_tune frf\n", path.c_str());
    return 2;
  }
  std::size_t in_band = 0, trusted = 0;
  double worst_db = 0, worst_deg = 0, f_db = 0, f_deg = 0, cont_db = 0, cont_deg = 0;
  std::printf(
      "| Hz | measured dB | model dB | error dB | error deg | coherence |\n| --- | --- | --- | --- | --- | "
      "--- |\n");
  for (const Row& r : rows) {
    if (r.f < lo * (1 - 1e-9) || r.f > hi * (1 + 1e-9)) continue;
    ++in_band;
    if (!r.trusted) continue;
    ++trusted;
    const auto m = model(p, r.f);
    const double e_db = 20.0 * std::log10(r.magnitude / m.magnitude), e_deg = deg(r.phase, m.phase_rad);
    std::printf("| %.2f | %.2f | %.2f | %+.3f | %+.2f | %.4f |\n", r.f, 20.0 * std::log10(r.magnitude),
                20.0 * std::log10(m.magnitude), e_db, e_deg, r.coherence);
    if (std::fabs(e_db) > std::fabs(worst_db)) worst_db = e_db, f_db = r.f;
    if (std::fabs(e_deg) > std::fabs(worst_deg)) worst_deg = e_deg, f_deg = r.f;
    if (p.stage) {
      const auto c = model(p, r.f, true);
      cont_db = std::fmax(cont_db, std::fabs(20.0 * std::log10(r.magnitude / c.magnitude)));
      cont_deg = std::fmax(cont_deg, std::fabs(deg(r.phase, c.phase_rad)));
    }
  }
  const bool enough = in_band > 0 && trusted * 10 >= in_band * 9;
  const bool close = std::fabs(worst_db) <= 1.0 && std::fabs(worst_deg) <= 5.0;
  std::printf(
      "%s: %zu of %zu points from %.1f to %.1f Hz trusted (coherence >= 0.9); worst %+.3f dB at %.2f Hz, "
      "%+.2f deg at %.2f Hz: %s\n",
      name.c_str(), trusted, in_band, lo, hi, worst_db, f_db, worst_deg, f_deg,
      !enough ? "FAIL (fewer than 90 % trusted)"
      : close ? "within 1 dB and 5 degrees of the model"
              : "FAIL (more than 1 dB or 5 degrees off the model)");
  if (p.stage)
    std::printf(
        "(against the continuous model, which the simulator's 20 Euler steps per period lead at high "
        "frequencies: %.2f dB, %.1f deg)\n",
        cont_db, cont_deg);
  return enough && close ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  const std::string cmd = argv[1];
  Plant p;
  if (!plant(argv[2], p)) return usage();
  if (cmd == "mode" && argc == 3 && !p.stage) {
    std::printf("%.4f\n", p.screw.nut_mode_hz());
    return 0;
  }
  if (cmd == "model" && argc == 4 && p.stage) {
    std::ofstream out(argv[3]);
    out << "freq_hz,magnitude,phase_rad\n";
    char line[96];
    for (int i = 1; i < 1000; ++i) {
      const auto g = model(p, 0.5 * i);
      std::snprintf(line, sizeof line, "%.1f,%.10g,%.10g\n", g.freq_hz, g.magnitude, g.phase_rad);
      out << line;
    }
    return out ? 0 : 2;
  }
  if (cmd == "compare" && argc == 6) {
    const double lo = std::strtod(argv[4], nullptr);
    const double hi =
        std::string(argv[5]) == "mode" && !p.stage ? p.screw.nut_mode_hz() : std::strtod(argv[5], nullptr);
    if (!(lo > 0.0 && hi > lo)) return usage();
    return compare(p, argv[2], argv[3], lo, hi);
  }
  return usage();
}
