// SPDX-License-Identifier: MIT
// Paper 2's design procedure checked on one machine (what --sweep runs on each variant): steps I-IV
// (run_design), then the paper's criteria on the circles and steps. Computation only.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace paper2 {

struct Variant {
  const char* name;
  double mass{1}, friction{1}, stiffness{1}, rate{1};  // factors on the machine's values
};
struct SweepRow {
  std::string name;
  Design d;
  double mode_hz{0}, circle_cm{0}, circle_conv{0}, a_cm{0}, a_pid{0}, b_cm{0}, b_pid{0};
  StepResult s100x{}, s100y{}, s1mx{}, s1my{};
  std::vector<std::string> fails;
  double seconds{0};
};

inline Machine variant_of(const Machine& m, const Variant& v) {
  Machine r = m;
  r.loop_hz = m.loop_hz * v.rate;
  for (auto* p : {&r.x, &r.y}) {
    p->table_mass *= v.mass;
    p->stiffness *= v.stiffness;
    if (p->friction.model == ptp::sim::FrictionModel::lugre) {
      p->set_lugre(p->friction.coulomb * v.friction, p->pre_sliding());
    } else {
      p->set_coulomb(p->friction.coulomb * v.friction);
    }
  }
  return r;
}

inline SweepRow sweep_one(const Machine& m, const DesignChoices& dc, const Variant& v) {
  SweepRow row;
  row.name = v.name;
  row.d = run_design(variant_of(m, v), dc);
  row.mode_hz = row.d.machine.axis(true).nut_mode_hz();
  if (!row.d.failure.empty()) {
    row.fails.push_back("design: " + row.d.failure);
    return row;
  }
  const auto radial = [&](Ctrl c, double a, double f) {
    const double period = 1000.0 / f;
    return contour(run_xy<double>(row.d, c, circle_axis(a, f, false), circle_axis(a, f, true), 2 * period),
                   period, 2 * period, a)
        .radial_um;
  };
  row.circle_cm = radial(Ctrl::cm_nctf, 5000, 0.5);
  row.circle_conv = radial(Ctrl::nctf, 5000, 0.5);
  row.a_cm = radial(Ctrl::cm_nctf, 5000, 1.0);
  row.a_pid = radial(Ctrl::pid, 5000, 1.0);
  row.b_cm = radial(Ctrl::cm_nctf, 1.0, 0.5);
  row.b_pid = radial(Ctrl::pid, 1.0, 0.5);
  row.s100x = run_step<double>(row.d, Ctrl::cm_nctf, true, 0.1, 300.0, 0.05);
  row.s100y = run_step<double>(row.d, Ctrl::cm_nctf, false, 0.1, 300.0, 0.05);
  row.s1mx = run_step<double>(row.d, Ctrl::cm_nctf, true, 1000.0, 300.0, 0.05);
  row.s1my = run_step<double>(row.d, Ctrl::cm_nctf, false, 1000.0, 300.0, 0.05);
  // the paper's criteria (docs/paper2.md), and step IV against the model's nut mode
  if (row.d.params.use_notch && std::fabs(row.d.notch_hz - row.mode_hz) > 0.03 * row.mode_hz)
    row.fails.push_back("notch not within 3 % of the nut mode");
  if (!row.d.params.use_notch) row.fails.push_back("no notch");
  if (row.circle_conv / row.circle_cm < 50) row.fails.push_back("conventional / CM < 50 on the 5 mm circle");
  if (row.a_pid / row.a_cm < 2) row.fails.push_back("PI-D / CM < 2 on A");
  if (row.b_pid / row.b_cm < 2) row.fails.push_back("PI-D / CM < 2 on B");
  for (const auto* st : {&row.s1mx, &row.s1my})
    if (st->overshoot_um > 0.01 * 1000.0) row.fails.push_back("1 mm step overshoots by more than 1 %");
  for (const auto* st : {&row.s100x, &row.s100y})
    if (st->overshoot_um > 0.005 || st->settle_ms > 300.0)
      row.fails.push_back("100 nm step: overshoot or settling");
  // the paper's Fig. 14: smooth (the goal: no fall back beyond 5 nm)
  if (std::max(row.s100x.dip_um, row.s100y.dip_um) > 0.005)
    row.fails.push_back("100 nm step not smooth (falls back > 5 nm)");
  return row;
}

}  // namespace paper2
