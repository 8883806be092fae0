// SPDX-License-Identifier: MIT
// The machine description: one key = value file (--config, or --set key=value) that holds the
// plant, the loop rate and the sensors of the machine a design is for. ptp_paper1 (a linear
// stage), ptp_paper2 (a ball-screw XY table) and ptp_tune (the loop rate and current limit its
// logs are checked against) read the same keys; docs/machine.md lists them.
//
//   loop.rate_hz            the control loop's rate; every plant's period is 1 / rate
//   plant.<field>           a ball-screw parameter for both axes (paper 2), e.g. plant.table_mass
//   plant.x.<field>, plant.y.<field>   one axis only (after plant.<field>)
//
// Contradictory settings are an error that names both keys (where they were given), never a
// silent choice: plant.period_s against loop.rate_hz, a controller limit above the amplifier's.
#pragma once

#include <ptp/sim/ball_screw.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "host_io.hpp"

namespace host {

/// loop.rate_hz (default `def`), and plant.period_s only if it agrees with it.
inline bool read_loop_rate(ParamSet& ps, double def, double& rate_hz, std::string& err) {
  rate_hz = def;
  if (!ps.get("loop.rate_hz", rate_hz, err)) return false;
  if (!(rate_hz > 0.0) || rate_hz > 1e6) {
    err = ps.where("loop.rate_hz") + ": loop.rate_hz must be in (0, 1e6] Hz";
    return false;
  }
  if (ps.has("plant.period_s")) {
    double period = 0.0;
    if (!ps.get("plant.period_s", period, err)) return false;
    if (!(std::fabs(period * rate_hz - 1.0) < 1e-9)) {
      err = "plant.period_s = " + std::to_string(period) + " (" + ps.where("plant.period_s") +
            ") contradicts loop.rate_hz = " + std::to_string(rate_hz) + " (" + ps.where("loop.rate_hz") +
            "): the plant is sampled by the loop; set only loop.rate_hz";
      return false;
    }
  }
  return true;
}

/// The ball-screw keys of one axis: `prefix` is "plant." (both axes) or "plant.x." / "plant.y.".
/// Friction: plant.coulomb_Nm (the Coulomb torque at the motor) keeps the model (LuGre's
/// bristle stiffness follows it for the same pre-sliding distance), plant.pre_sliding_um the
/// LuGre pre-sliding distance. Sensors: plant.laser_nm (the table sensor's count),
/// plant.encoder_counts_per_rev.
inline bool read_ball_screw(ParamSet& ps, const std::string& prefix, ptp::sim::BallScrewParams& p,
                            std::string& err) {
  const auto key = [&](const char* f) { return prefix + f; };
  double coulomb = p.friction.coulomb, pre_um = p.pre_sliding() * 1e6, laser_nm = p.laser.resolution * 1e9;
  const bool lugre = p.friction.model == ptp::sim::FrictionModel::lugre;
  const bool ok =
      ps.get(key("inertia"), p.inertia, err) && ps.get(key("torque_constant"), p.torque_constant, err) &&
      ps.get(key("lead"), p.lead, err) && ps.get(key("table_mass"), p.table_mass, err) &&
      ps.get(key("stiffness"), p.stiffness, err) && ps.get(key("nut_damping"), p.nut_damping, err) &&
      ps.get(key("motor_viscous"), p.motor_viscous, err) &&
      ps.get(key("current_limit"), p.current_limit, err) &&
      ps.get_int(key("delay_samples"), p.delay_samples, err) &&
      ps.get_int(key("substeps"), p.substeps, err) && ps.get(key("coulomb_Nm"), coulomb, err) &&
      ps.get(key("pre_sliding_um"), pre_um, err) && ps.get(key("laser_nm"), laser_nm, err) &&
      ps.get(key("encoder_counts_per_rev"), p.encoder_counts_per_rev, err);
  if (!ok) return false;
  if (lugre) {
    if (!(pre_um > 0.0)) {
      err = key("pre_sliding_um") + ": the LuGre pre-sliding distance must be > 0";
      return false;
    }
    p.set_lugre(coulomb, pre_um * 1e-6);
  } else {
    p.friction.coulomb = coulomb;
    if (p.friction.breakaway < coulomb) p.friction.breakaway = coulomb;
  }
  p.laser.resolution = laser_nm * 1e-9;
  if (const ptp::Status st = p.validate(); ptp::is_error(st)) {
    err = st == ptp::Status::out_of_range
              ? "the " + prefix + "* parameters cannot be simulated: the nut mode (" + prefix +
                    "stiffness, " + prefix + "table_mass, " + prefix +
                    "inertia) is not resolved by one integration substep (" + prefix + "substeps)"
              : "the " + prefix + "* parameters are rejected by the plant model (" + ptp::to_string(st) +
                    "): check signs and ranges";
    return false;
  }
  return true;
}

/// The keys read_ball_screw takes, for --help and the docs.
inline std::vector<std::string> ball_screw_keys() {
  return {
      "inertia",       "torque_constant",       "lead",          "table_mass", "stiffness",  "nut_damping",
      "motor_viscous", "current_limit",         "delay_samples", "substeps",   "coulomb_Nm", "pre_sliding_um",
      "laser_nm",      "encoder_counts_per_rev"};
}

/// Paper 1's plant keys (ptp_paper1 reads them as plant.<key>; docs/paper1.md lists them).
inline std::vector<std::string> linear_stage_keys() {
  return {"mass",        "damping",       "kv",       "kvi",          "lowpass_hz",
          "force_limit", "delay",         "substeps", "coulomb",      "breakaway",
          "cogging",     "cogging_pitch", "ripple",   "random_force", "encoder_um"};
}

/// For a reader that takes only some keys of a machine file (ptp_tune --machine): whether `key` is
/// one the machine description defines. The loop and plant keys are checked by name (either
/// paper's plant, a ball-screw key also per axis); the design choices (design.*, pi.*, notch.*,
/// ilc.*, smc.*, fir.*, ctrl.*, move.*, friction.*, ripple.*, run.*) by their prefix, since the
/// demos read and check them. Empty when known, else why not.
inline std::string unknown_machine_key(const std::string& key) {
  if (key == "loop.rate_hz" || key == "plant.period_s") return "";
  for (const char* pre :
       {"design.", "pi.", "notch.", "ilc.", "smc.", "fir.", "ctrl.", "move.", "friction.", "ripple.", "run."})
    if (key.rfind(pre, 0) == 0) return "";
  if (key.rfind("plant.", 0) == 0) {
    std::string field = key.substr(6);
    bool per_axis = false;
    if (field.rfind("x.", 0) == 0 || field.rfind("y.", 0) == 0) {
      field = field.substr(2);
      per_axis = true;
    }
    for (const auto& k : ball_screw_keys())
      if (field == k) return "";
    if (!per_axis)
      for (const auto& k : linear_stage_keys())
        if (field == k) return "";
    return key + " is not a plant key (docs/machine.md, docs/paper1.md)";
  }
  return key + " is no key of a machine description (loop.*, plant.* or a design choice: docs/machine.md)";
}

}  // namespace host
