// SPDX-License-Identifier: MIT
// Paper 2's experiments as computations (ptp_paper2 prints them; nothing here prints): the circles,
// inputs A-D, the 1 mm and 100 nm steps on a designed machine, and the circles at places of the travel.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "scenario.hpp"

namespace paper2 {

struct ContourRow {
  std::string input;
  Ctrl ctrl;
  Contour c;
  double paper;  // paper's radial error (circles) or trajectory overshoot (squares), um; NaN if none
};
struct StepRow {
  double size_um;
  bool x_axis;
  Ctrl ctrl;
  StepResult r;
};

struct Results {
  std::vector<ContourRow> contours;
  std::vector<StepRow> steps;
  double notch_on_circle{0}, notch_on_step{0};
  std::vector<std::pair<std::string, XYTrace>> traces;
};

inline Results run_all(const Design& d, bool quick, bool keep_traces) {
  Results R;
  struct C {
    const char* name;
    double a, f;
    bool square;
    std::vector<std::pair<Ctrl, double>> ctrls;  // controller, paper figure
  };
  const double nan = NAN;
  const std::vector<C> cs = {
      {"circle_5mm_0.5Hz",
       5000.0,
       0.5,
       false,
       {{Ctrl::nctf, 206.0}, {Ctrl::cm_nctf, 3.891}, {Ctrl::pid, nan}}},
      {"A", 5000.0, 1.0, false, {{Ctrl::pid, 25.1}, {Ctrl::cm_nctf, 3.81}}},
      {"B", 1.0, 0.5, false, {{Ctrl::pid, 0.1267}, {Ctrl::cm_nctf, 0.0436}}},
      {"C", 5000.0, 1.0 / 0.9, true, {{Ctrl::pid, 540.0}, {Ctrl::cm_nctf, 549.0}}},
      {"D", 1.0, 1.0 / 1.801, true, {{Ctrl::pid, 0.238}, {Ctrl::cm_nctf, 0.0877}}},
      {"circle_5um_0.1Hz", 5.0, 0.1, false, {{Ctrl::cm_nctf, 0.0201}}},
      {"circle_100nm_0.25Hz", 0.1, 0.25, false, {{Ctrl::cm_nctf, 0.0100}}},
  };
  for (const auto& c : cs) {
    const double period = 1000.0 / c.f;  // ms
    // one period to settle, then measure one period (the 0.1 Hz circle: quick mode skips it)
    if (quick && c.f < 0.2) continue;
    for (const auto& [ctrl, paper] : c.ctrls) {
      const AxisRef rx = c.square ? square_axis(c.a, period * 1e-3, false) : circle_axis(c.a, c.f, false);
      const AxisRef ry = c.square ? square_axis(c.a, period * 1e-3, true) : circle_axis(c.a, c.f, true);
      double on = 0;
      const XYTrace tr = run_xy<double>(d, ctrl, rx, ry, 2 * period, &on);
      const Contour m = contour(tr, period, 2 * period, c.square ? 0.0 : c.a, c.square ? c.a : 0.0);
      R.contours.push_back({c.name, ctrl, m, paper});
      if (std::string(c.name) == "circle_5mm_0.5Hz" && ctrl == Ctrl::cm_nctf) R.notch_on_circle = on;
      if (keep_traces) R.traces.emplace_back(std::string(c.name) + "_" + name(ctrl), tr);
    }
  }
  for (double size : {1000.0, 0.1}) {
    for (bool x : {true, false}) {
      for (Ctrl c : {Ctrl::nctf, Ctrl::cm_nctf, Ctrl::pid}) {
        if (size > 1.0 && c == Ctrl::nctf) continue;  // Fig. 15: PI-D vs CM; Fig. 14: both NCTFs
        XYTrace tr;
        const StepResult r = run_step<double>(d, c, x, size, 300.0, 0.05, &tr);
        R.steps.push_back({size, x, c, r});
        if (keep_traces)
          R.traces.emplace_back(
              std::string("step_") + (size > 1 ? "1mm_" : "100nm_") + (x ? "x_" : "y_") + name(c), tr);
      }
    }
  }
  return R;
}

/// Circle B (1 um, 0.5 Hz) and the 100 nm circle (0.25 Hz) centred at `centre_um`, with the sensors'
/// counts at the axes' zero moved to `origin_m` (and a laser of `laser_m` resolution when > 0): the
/// radial and Y errors over the second period (nm) and the X currents, sample for sample.
template <class T>
struct CircleFigures {
  double b_nm, b_ey_nm, c_nm, c_ey_nm;
  std::vector<double> ux;
};
template <class T>
CircleFigures<T> circles_at(Design d, double origin_m, double centre_um, double laser_m = 0.0) {
  d.machine.origin_m = origin_m;
  if (laser_m > 0.0) d.machine.x.laser.resolution = d.machine.y.laser.resolution = laser_m;
  const auto circ = [&](double a, double f, bool cosine) {
    AxisRef r = circle_axis(a, f, cosine);
    r.s.offset = centre_um;
    return r;
  };
  const auto run = [&](double a, double f) {
    const double period = 1000.0 / f;
    XYTrace t = run_xy<T>(d, Ctrl::cm_nctf, circ(a, f, false), circ(a, f, true), 2 * period);
    for (auto* v : {&t.x, &t.y, &t.xr, &t.yr})
      for (double& e : *v) e -= centre_um;
    return std::pair{contour(t, period, 2 * period, a), t.ux};
  };
  const auto [b, ub] = run(1.0, 0.5);
  const auto [c, uc] = run(0.1, 0.25);
  CircleFigures<T> r{b.radial_um * 1e3, b.max_y_um * 1e3, c.radial_um * 1e3, c.max_y_um * 1e3, ub};
  r.ux.insert(r.ux.end(), uc.begin(), uc.end());
  return r;
}

}  // namespace paper2
