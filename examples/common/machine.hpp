// SPDX-License-Identifier: MIT
// The machine description: one key = value file (--config, or --set key=value) that holds the
// plant, the loop rate and the sensors of the machine a design is for. ptp_paper1 (a linear
// stage), ptp_paper2 (a ball-screw XY table) and ptp_tune (the loop rate and current limit its
// logs are checked against) read the same keys; docs/machine.md lists them.
//
//   loop.rate_hz            the control loop's rate; every plant's period is 1 / rate
//   plant.<field>           a plant parameter (docs/simulation.md's reference): paper 2's ball
//                           screw for both axes, e.g. plant.table_mass; paper 1's linear stage
//   plant.x.<field>, plant.y.<field>   one axis of the ball screw only (after plant.<field>)
//
// Contradictory settings are an error that names both keys (where they were given), never a
// silent choice: plant.period_s against loop.rate_hz, a controller limit above the amplifier's.
#pragma once

#include <ptp/sim/ball_screw.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "host_io.hpp"
#include "param_keys.hpp"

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

/// The struct an error of a plant's check() is in, as its key prefix (`plant`, `plant.friction`, ...).
inline std::string key_prefix_of(const ptp::ErrorInfo& e, const std::string& plant,
                                 const std::vector<std::pair<std::string, std::string>>& nested) {
  for (const auto& [where, member] : nested)
    if (where == e.where) return plant + "." + member;
  return plant;
}

/// The ball-screw keys of one axis: `prefix` is "plant." (both axes) or "plant.x." / "plant.y.".
/// Every `BallScrewParams` field but `period` (from loop.rate_hz) by its name, the laser's and the
/// disturbance's as `laser.<field>` and `disturbance.<field>` (docs/simulation.md's reference).
/// Friction at the motor is set by two keys that keep LuGre consistent: plant.coulomb_Nm (the
/// Coulomb torque; LuGre's bristle stiffness follows it for the same pre-sliding distance) and
/// plant.pre_sliding_um (the LuGre pre-sliding distance, table side). On an error `out` is
/// unchanged.
inline bool read_ball_screw(ParamSet& ps, const std::string& prefix, ptp::sim::BallScrewParams& out,
                            std::string& err) {
  ptp::sim::BallScrewParams p = out;
  const std::string axis = prefix.substr(0, prefix.size() - 1);  // "plant" or "plant.x"
  FieldKeys<ptp::sim::BallScrewParams> screw(axis, {"period"});
  FieldKeys<ptp::sim::SensorParams> laser(axis + ".laser");
  FieldKeys<ptp::sim::DisturbanceParams> dist(axis + ".disturbance");
  double coulomb = p.friction.coulomb, pre_um = p.pre_sliding() * 1e6;
  const bool lugre = p.friction.model == ptp::sim::FrictionModel::lugre;
  const bool ok = screw.read(ps, err) && laser.read(ps, err) && dist.read(ps, err) &&
                  ps.get(prefix + "coulomb_Nm", coulomb, err) &&
                  ps.get(prefix + "pre_sliding_um", pre_um, err);
  if (!ok) return false;
  screw.apply(p);
  laser.apply(p.laser);
  dist.apply(p.disturbance);
  if (lugre) {
    if (!(pre_um > 0.0)) {
      err = prefix + "pre_sliding_um: the LuGre pre-sliding distance must be > 0";
      return false;
    }
    p.set_lugre(coulomb, pre_um * 1e-6);
  } else {
    p.friction.coulomb = coulomb;
    if (p.friction.breakaway < coulomb) p.friction.breakaway = coulomb;
  }
  if (const ptp::ErrorInfo e = p.check(); ptp::is_error(e.status)) {
    if (std::string(e.where) == "Friction") {
      err = prefix + "coulomb_Nm / " + prefix + "pre_sliding_um: the friction is rejected (" +
            ptp::to_string(e.status) + ", Friction." + e.field + ")";
    } else if (e.status == ptp::Status::out_of_range) {
      err = "the " + prefix + "* parameters cannot be simulated: the nut mode (" + prefix + "stiffness, " +
            prefix + "table_mass, " + prefix + "inertia) is not resolved by one integration substep (" +
            prefix + "substeps)";
    } else {
      err = key_prefix_of(e, axis, {{"Sensor", "laser"}, {"Disturbance", "disturbance"}}) + "." + e.field +
            ": " + ptp::to_string(e.status) + " (docs/simulation.md, the parameter reference)";
    }
    return false;
  }
  out = p;
  return true;
}

/// The keys after `plant.` of a plant: its own fields' but those in `owned`, then each nested
/// struct's as `<member>.<field>`.
template <class P, class... Nested>
std::vector<std::string> plant_keys(std::vector<std::string> owned, const FieldKeys<Nested>&... nested) {
  std::vector<std::string> k = FieldKeys<P>("", std::move(owned)).keys();
  const auto append = [&k](const std::vector<std::string>& more) {
    k.insert(k.end(), more.begin(), more.end());
  };
  (append(nested.keys()), ...);
  return k;
}

/// The keys read_ball_screw takes (after `plant.`), for --help and the docs.
inline std::vector<std::string> ball_screw_keys() {
  std::vector<std::string> k =
      plant_keys<ptp::sim::BallScrewParams>({"period"}, FieldKeys<ptp::sim::SensorParams>("laser"),
                                            FieldKeys<ptp::sim::DisturbanceParams>("disturbance"));
  k.emplace_back("coulomb_Nm");
  k.emplace_back("pre_sliding_um");
  return k;
}

/// Paper 1's plant keys (ptp_paper1 reads them as plant.<key>): every `LinearStageParams` field but
/// `period` (from loop.rate_hz), and its friction's, disturbance's and encoder's as
/// `friction.<field>`, `disturbance.<field>`, `encoder.<field>` (docs/simulation.md's reference).
inline std::vector<std::string> linear_stage_keys() {
  return plant_keys<ptp::sim::LinearStageParams>({"period"}, FieldKeys<ptp::sim::FrictionParams>("friction"),
                                                 FieldKeys<ptp::sim::DisturbanceParams>("disturbance"),
                                                 FieldKeys<ptp::sim::SensorParams>("encoder"));
}

/// Read paper 1's plant keys into `out` and check it; err names the key of the first field the plant
/// model refuses, and `out` is then unchanged.
inline bool read_linear_stage(ParamSet& ps, ptp::sim::LinearStageParams& out, std::string& err) {
  ptp::sim::LinearStageParams p = out;
  FieldKeys<ptp::sim::LinearStageParams> stage("plant", {"period"});
  FieldKeys<ptp::sim::FrictionParams> friction("plant.friction");
  FieldKeys<ptp::sim::DisturbanceParams> dist("plant.disturbance");
  FieldKeys<ptp::sim::SensorParams> encoder("plant.encoder");
  if (!(stage.read(ps, err) && friction.read(ps, err) && dist.read(ps, err) && encoder.read(ps, err)))
    return false;
  stage.apply(p);
  friction.apply(p.friction);
  dist.apply(p.disturbance);
  encoder.apply(p.encoder);
  const ptp::ErrorInfo e = p.check();
  if (!ptp::is_error(e.status)) {
    out = p;
    return true;
  }
  if (e.status == ptp::Status::out_of_range) {
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.4g", (p.kv + p.damping) / p.mass);
    err = "the plant cannot be simulated: (plant.kv + plant.damping) / plant.mass = " + std::string(rate) +
          " 1/s is not resolved by one integration substep: check plant.mass and plant.kv, or raise "
          "plant.substeps";
  } else {
    err = key_prefix_of(e, "plant",
                        {{"Friction", "friction"}, {"Disturbance", "disturbance"}, {"Sensor", "encoder"}}) +
          "." + e.field + ": " + ptp::to_string(e.status) + " (docs/simulation.md, the parameter reference)";
  }
  return false;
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
