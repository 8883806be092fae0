// SPDX-License-Identifier: MIT
// ptp_paper2's settings: the machine (loop.* and plant.* keys, docs/machine.md) and the design
// choices (design.*, docs/paper2.md) read from --config / --set, each range checked.
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>

#include "../common/host_io.hpp"
#include "../common/machine.hpp"
#include "../common/param_keys.hpp"
#include "scenario.hpp"

namespace paper2 {

/// The machine from --config/--set: Table 1 at 5 kHz with friction `fr`, then the loop.* and
/// plant.* keys (examples/common/machine.hpp, docs/machine.md).
inline bool read_machine(host::ParamSet& ps, Friction fr, Machine& m, std::string& err) {
  m = Machine::paper(fr);
  return host::read_loop_rate(ps, m.loop_hz, m.loop_hz, err) &&
         host::read_ball_screw(ps, "plant.", m.x, err) && host::read_ball_screw(ps, "plant.", m.y, err) &&
         host::read_ball_screw(ps, "plant.x.", m.x, err) && host::read_ball_screw(ps, "plant.y.", m.y, err);
}

/// The design choices from --config/--set (design.*); false, with the reason printed, on an error.
/// design.u_s defaults to the amplifier's limit (the smaller plant current_limit); above it, it
/// contradicts the machine.
inline bool read_design_choices(host::ParamSet& ps, const Machine& m, DesignChoices& dc) {
  std::string err;
  dc.u_s = std::min(m.x.current_limit, m.y.current_limit);
  if (!host::FieldKeys<DesignChoices>("design", {}).read_into(ps, dc, err)) {
    std::fprintf(stderr, "ptp_paper2: %s\n", err.c_str());
    return false;
  }
  const double amp = std::min(m.x.current_limit, m.y.current_limit);
  if (dc.u_s > amp) {
    const char* k = m.x.current_limit <= m.y.current_limit ? "x" : "y";
    std::fprintf(
        stderr,
        "ptp_paper2: design.u_s = %g A (%s) contradicts the %s axis's plant current_limit = %g A (%s): the "
        "controller's limit cannot exceed the amplifier's\n",
        dc.u_s, ps.where("design.u_s").c_str(), k, amp,
        ps.has(std::string("plant.") + k + ".current_limit")
            ? ps.where(std::string("plant.") + k + ".current_limit").c_str()
            : ps.where("plant.current_limit").c_str());
    return false;
  }
  return true;
}

}  // namespace paper2
