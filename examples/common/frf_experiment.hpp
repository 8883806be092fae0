// SPDX-License-Identifier: MIT
// Frequency-response experiments on the simulated axes, as firmware would run them: the loop closed
// (a P loop on paper 1's stage, a PD loop on paper 2's ball screw, the D on the motor encoder), an
// Excitation block's signal added to the controller's output, its slow motion added to a reference
// held in integer counts, and the three signals design::estimate_frf needs logged per sample:
// the excitation, the command the plant received and the measured position relative to the start.
// Host code: the records are std::vector.
#pragma once

#include <ptp/axis/position.hpp>
#include <ptp/machine/excitation.hpp>
#include <ptp/sim/ball_screw.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace host {

/// One logged experiment: per sample, the excitation, the plant's command and the position
/// (measured, relative to the first sample, in the plant's unit: m).
struct FrfRecord {
  double sample_rate_hz{0.0};
  std::vector<double> excitation, command, position;
};

/// A reading in counts of `count_m` (the sensor's resolution), as the encoder interface gives it.
inline ptp::Position reading_counts(double measured_m, double count_m) {
  return ptp::Position::from_counts(static_cast<std::int64_t>(std::llround(measured_m / count_m)));
}

/// The loop of either experiment: `law(e, v_motion)` is the controller's output for the error e [m]
/// (formed exactly in counts of `count_m`) and the slow motion's speed [m/s]; the excitation is
/// added to it; `plant_step(u)` applies u and returns the next reading [m].
template <class Law, class Step>
FrfRecord loop_experiment(double rate_hz, double count_m, double first_reading_m,
                          const ptp::ExcitationParams& ex_params, double seconds, Law law, Step plant_step) {
  FrfRecord r;
  ptp::Excitation<double, ptp::excite::Prbs> ex;
  if (ptp::is_error(ex.set_params(ex_params))) return r;
  r.sample_rate_hz = rate_hz;
  const double motion_m_per_s = ex_params.motion_counts_per_s * count_m;
  const ptp::Position start = reading_counts(first_reading_m, count_m);
  ptp::Position ref = start, pos = start;
  const auto n = static_cast<std::size_t>(seconds * rate_hz);
  for (auto* v : {&r.excitation, &r.command, &r.position}) v->reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = ex.step();
    const double u = law((ref - pos).to_double() * count_m, ex.done() ? 0.0 : motion_m_per_s) + x;
    r.excitation.push_back(x);
    r.command.push_back(u);
    r.position.push_back((pos - start).to_double() * count_m);
    ref = ref + ex.motion();
    pos = reading_counts(plant_step(u), count_m);
  }
  return r;
}

/// Paper 1's stage under a P loop, Kp [1/s]: v = Kp e + v_motion + x. The excitation's amplitude
/// is in m/s, its motion in encoder counts per second.
inline FrfRecord stage_experiment(const ptp::sim::LinearStageParams& stage, double kp_per_s,
                                  const ptp::ExcitationParams& ex_params, double seconds) {
  ptp::sim::LinearStage plant;
  if (ptp::is_error(plant.set_params(stage))) return {};
  const double count = stage.encoder.resolution > 0.0 ? stage.encoder.resolution : 1e-9;
  return loop_experiment(
      1.0 / stage.period, count, plant.measured(), ex_params, seconds,
      [&](double e, double v_motion) { return kp_per_s * e + v_motion; },
      [&](double u) { return plant.step(u); });
}

/// Paper 2's ball screw under a PD loop: i = Kp e - Kd (v_motor - v_motion) + x [A], e from the
/// laser, the velocity from the motor encoder (collocated: the nut mode is not excited by the D
/// term). The excitation's amplitude is in A, its motion in laser counts per second.
inline FrfRecord screw_experiment(const ptp::sim::BallScrewParams& screw, double kp_a_per_m,
                                  double kd_a_s_per_m, const ptp::ExcitationParams& ex_params,
                                  double seconds) {
  ptp::sim::BallScrew plant;
  if (ptp::is_error(plant.set_params(screw))) return {};
  const double count = screw.laser.resolution > 0.0 ? screw.laser.resolution : 1e-9;
  double motor_prev = plant.motor_position_measured();
  return loop_experiment(
      1.0 / screw.period, count, plant.laser(), ex_params, seconds,
      [&](double e, double v_motion) {
        const double motor = plant.motor_position_measured();
        const double v = (motor - motor_prev) / screw.period;
        motor_prev = motor;
        return kp_a_per_m * e - kd_a_s_per_m * (v - v_motion);
      },
      [&](double i) { return plant.step(i); });
}

}  // namespace host
