// SPDX-License-Identifier: MIT
// ptp_plants — open-loop responses of the two simulated plants, as CSV (for docs/simulation.md).
//
//   ptp_plants DIR
//
// paper1_open_loop.csv : the linear stage's drive loop answering a 0.1 m/s velocity-command
//                        step (no position loop), with the default friction and disturbances.
// paper2_open_loop.csv : the X and Y ball-screw axes answering a 1 A current step held for 0.2 s,
//                        then the drive cut to zero (free deceleration: the NCT of paper 2).
#include <ptp/sim/ball_screw.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "../common/checked.hpp"
#include "../common/host_io.hpp"

int main(int argc, char** argv) {
  const std::string arg = argc == 2 ? argv[1] : "";
  if (arg == "--help" || arg == "-h") {
    std::printf("usage: ptp_plants DIR   (the open-loop responses of both papers' plants, as CSV)\n");
    return 0;
  }
  if (argc != 2 || arg.empty() || arg[0] == '-') {  // an option is not a directory name
    std::fprintf(stderr, "usage: ptp_plants DIR\n");
    return 2;
  }
  const std::filesystem::path dir = arg;
  std::string err;
  if (!host::output_dir(arg, err)) {
    std::fprintf(stderr, "ptp_plants: %s\n", err.c_str());
    return 2;
  }

  ptp::sim::LinearStage st;
  std::vector<double> t, x_mm, v;
  for (int k = 0; k < 200; ++k) {
    t.push_back(k * 1e-3);
    x_mm.push_back(st.position() * 1e3);
    v.push_back(st.velocity());
    st.step(k >= 10 ? 0.1 : 0.0);
  }
  host::Csv().col("t_s", t).col("x_mm", x_mm).col("v_m_s", v).write(dir / "paper1_open_loop.csv");

  ptp::sim::BallScrew bx, by;
  ptp_examples::require(bx.set_params(ptp::sim::BallScrewParams::x_axis()), "X axis plant");
  ptp_examples::require(by.set_params(ptp::sim::BallScrewParams::y_axis()), "Y axis plant");
  std::vector<double> t2, xx, vx, xy, vy, ix;
  for (int k = 0; k < 2500; ++k) {
    const double i = (k >= 50 && k < 1050) ? 1.0 : 0.0;
    t2.push_back(k * 2e-4);
    xx.push_back(bx.table_position() * 1e3);
    vx.push_back(bx.table_velocity() * 1e3);
    xy.push_back(by.table_position() * 1e3);
    vy.push_back(by.table_velocity() * 1e3);
    ix.push_back(i);
    bx.step(i);
    by.step(i);
  }
  host::Csv()
      .col("t_s", t2)
      .col("current_A", ix)
      .col("x_mm", xx)
      .col("x_v_mm_s", vx)
      .col("y_mm", xy)
      .col("y_v_mm_s", vy)
      .write(dir / "paper2_open_loop.csv");
  std::printf("wrote %s/paper1_open_loop.csv and paper2_open_loop.csv\n", dir.c_str());
  return 0;
}
