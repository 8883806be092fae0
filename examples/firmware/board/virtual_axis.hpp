// SPDX-License-Identifier: MIT
// The virtual boards: ptp's simulated plants behind the hardware a controller sees, so the board
// examples run on QEMU as on a machine. The control interrupt reads counter registers that wrap
// (16 bits) and writes an integer command; the plant then advances one period outside that
// interrupt, in PendSV (board::request_deferred), as the real mechanism moves on its own while
// the controller waits for the next sample. The plants' double math is thus never in the control
// interrupt's code, which ctest firmware.no_double.<example>.<core> proves from the disassembly.
//
//   VirtualAxis   paper 2's X (or Y) ball-screw axis: the laser's counter (1.24 nm) on the table,
//                 the motor encoder's (lead / 2^20) on the drive side, both 16 bits, the current
//                 in uA. A sensor fault can be injected: from a chosen sample on the laser
//                 reports a lost signal (its status bit) and its counter stops.
//   VirtualStage  paper 1's linear stage: one encoder (0.5 um) of 16 bits, the command in the
//                 drive's unit (paper 1: 1/32768 of full scale per count, the 16-bit DAC's code).
// The counters read `origin` counts at the plant's zero: the axis anywhere on its travel.
#pragma once

#include <ptp/sim/ball_screw.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

#include "board.hpp"
#include "stm32f4_board.hpp"

namespace board {

class VirtualAxis {
 public:
  static constexpr double laser_count_m = 1.24e-9;
  static constexpr double motor_count_m = 2e-3 / 1048576.0;  // lead / 2^20

  explicit VirtualAxis(double period_us) noexcept : period_us_(period_us) {
    on_each_sample(&VirtualAxis::advance_thunk, this);
  }
  /// The X axis of paper 2 (or, with y_axis, the Y axis its step I runs on), at rest at 0.
  ptp::Status configure(bool y_axis = false) noexcept {
    return configure(y_axis ? ptp::sim::BallScrewParams::y_axis() : ptp::sim::BallScrewParams::x_axis());
  }
  /// Any ball screw (fw_board_frf: the X axis with a softer nut or a heavier table), at rest at 0.
  ptp::Status configure(ptp::sim::BallScrewParams p) noexcept {
    p.current_limit = 6.0;
    const ptp::Status s = plant_.set_params(p);
    read_sensors();
    return s;
  }
  /// The counters' values at the plant's zero (the axis's place on its travel).
  void set_origin(std::int64_t laser_counts, std::int64_t motor_counts) noexcept {
    laser_origin_ = laser_counts;
    motor_origin_ = motor_counts;
    read_sensors();
  }
  [[nodiscard]] Counters read_counters() const noexcept {
    return {static_cast<std::uint16_t>(static_cast<std::uint64_t>(laser_)),
            static_cast<std::uint16_t>(static_cast<std::uint64_t>(motor_)), laser_valid_};
  }
  /// Latched; the plant advances one period with it after the interrupt (PendSV).
  void write_command(std::int32_t microamps) noexcept {
    command_ua_ = disabled_ ? 0 : microamps;
    pending_ = true;
    request_deferred();
  }
  void disable() noexcept {
    disabled_ = true;
    command_ua_ = 0;
  }
  /// At rest with the table at x_um (the start of a contour). Thread level, timer stopped.
  void reset_to(double x_um) noexcept {
    plant_.reset(x_um * 1e-6);
    read_sensors();
  }
  [[nodiscard]] std::uint32_t now_us() const noexcept {
    return static_cast<std::uint32_t>(static_cast<double>(samples_) * period_us_);
  }
  /// The readings in um from the plant's zero (the logging examples, which record them).
  [[nodiscard]] double table_um() const noexcept { return plant_.laser() * 1e6; }
  [[nodiscard]] double motor_um() const noexcept { return plant_.motor_position_measured() * 1e6; }

  // --- for the test ---
  void inject_sensor_fault_at(std::uint32_t sample) noexcept { fault_at_ = sample; }
  [[nodiscard]] std::uint32_t samples() const noexcept { return samples_; }
  [[nodiscard]] bool disabled() const noexcept { return disabled_; }
  [[nodiscard]] std::int32_t last_command_ua() const noexcept { return command_ua_; }

 private:
  static void advance_thunk(void* self) noexcept { static_cast<VirtualAxis*>(self)->advance(); }
  // one period of the plant with the latched command, then the sensors (PendSV)
  void advance() noexcept {
    if (!pending_) return;
    pending_ = false;
    (void)plant_.step(static_cast<double>(command_ua_) * 1e-6);
    ++samples_;
    read_sensors();
  }
  void read_sensors() noexcept {
    if (samples_ >= fault_at_) {  // the laser's signal is lost: its counter stops
      laser_valid_ = false;
    } else {
      laser_ = laser_origin_ + std::llround(plant_.laser() / laser_count_m);
    }
    motor_ = motor_origin_ + std::llround(plant_.motor_position_measured() / motor_count_m);
  }

  ptp::sim::BallScrew plant_;
  double period_us_;
  std::int64_t laser_origin_{0}, motor_origin_{0}, laser_{0}, motor_{0};
  std::uint32_t samples_{0};
  std::uint32_t fault_at_{std::numeric_limits<std::uint32_t>::max()};
  std::int32_t command_ua_{0};
  bool pending_{false}, laser_valid_{true}, disabled_{false};
};
static_assert(Board<VirtualAxis>);

/// Paper 1's linear stage as a board (fw_board_ilc): one encoder for both counters, the command
/// in the drive's unit. A repetitive point-to-point task: return_after_this_sample(x0) puts the
/// stage back at rest at x0 once this sample's period has run, for the next repetition.
class VirtualStage {
 public:
  static constexpr double count_m = 0.5e-6;
  static constexpr double command_unit = 1.0 / 32768.0;  // m/s per count of the command
  explicit VirtualStage(double period_us) noexcept : period_us_(period_us) {
    on_each_sample(&VirtualStage::advance_thunk, this);
  }
  /// The libm-free plant (no random force) of the firmware examples: comparable with the host.
  [[nodiscard]] static ptp::sim::LinearStageParams params() noexcept {
    ptp::sim::LinearStageParams p;
    p.disturbance = ptp::sim::DisturbanceParams{};
    return p;
  }
  ptp::Status configure() noexcept {
    const ptp::Status s = plant_.set_params(params());
    read_sensor();
    return s;
  }
  void set_origin(std::int64_t counts) noexcept {
    origin_ = counts;
    read_sensor();
  }
  [[nodiscard]] Counters read_counters() const noexcept {
    const auto c = static_cast<std::uint16_t>(static_cast<std::uint64_t>(count_));
    return {c, c, true};
  }
  /// The command in the drive's unit (here its 16-bit DAC code), latched as VirtualAxis's.
  void write_command(std::int32_t code) noexcept {
    command_ = disabled_ ? 0 : code;
    pending_ = true;
    request_deferred();
  }
  void disable() noexcept { disabled_ = true; }
  [[nodiscard]] std::uint32_t now_us() const noexcept {
    return static_cast<std::uint32_t>(static_cast<double>(samples_) * period_us_);
  }
  /// After this sample's period the stage is back at rest at x0_m (the next repetition's start).
  void return_after_this_sample(double x0_m) noexcept {
    return_to_ = x0_m;
    returning_ = true;
  }

 private:
  static void advance_thunk(void* self) noexcept { static_cast<VirtualStage*>(self)->advance(); }
  void advance() noexcept {
    if (!pending_) return;
    pending_ = false;
    (void)plant_.step(static_cast<double>(command_) * command_unit);
    ++samples_;
    if (returning_) {
      plant_.reset(return_to_);
      returning_ = false;
    }
    read_sensor();
  }
  void read_sensor() noexcept { count_ = origin_ + std::llround(plant_.measured() / count_m); }

  ptp::sim::LinearStage plant_;
  double period_us_;
  double return_to_{0.0};
  std::int64_t origin_{0}, count_{0};
  std::uint32_t samples_{0};
  std::int32_t command_{0};
  bool pending_{false}, returning_{false}, disabled_{false};
};
static_assert(Board<VirtualStage>);

}  // namespace board
