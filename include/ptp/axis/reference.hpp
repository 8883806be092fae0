// SPDX-License-Identifier: MIT
// ptp/axis/reference.hpp — reference trajectories, evaluated at any sample k (so they can be read
// ahead of the current sample, as the look-ahead FIR needs).
//
//   Poly5Move       eq. 20 of paper 1: x = x0 + 6s[(t/Tf)^5 - 2.5(t/Tf)^4 + (5/3)(t/Tf)^3]
//   MoveSequence<N> up to N eq. 20 moves, each starting at its own time (paper 1 cases 2, 3)
//   LimitedMove     a rest-to-rest move within velocity, acceleration and jerk limits: seven
//                   phases of constant jerk (max_jerk 0: a trapezoidal velocity, three phases)
//   Sine            x = A sin(2 pi f t + phi) + offset (paper 2 circles: X sine, Y cosine)
//   Triangle        symmetric triangle of amplitude A and period P (paper 2 squares)
//
// Each returns a RefSample {x, v, a} at time t or sample k (t = k T). Before a move starts the
// reference holds its start value, after it ends the final value. double throughout: these are
// the descriptions a move is planned from, and the exact values the on-target generators are
// checked against. In the control interrupt, step a PathGenerator (path_generator.hpp: Poly5Move,
// MoveSequence, LimitedMove) or a PeriodicGenerator (periodic_generator.hpp: Sine, Triangle):
// integer arithmetic, absolute positions in counts, no double.
//
// Thread level (double math), every function.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "../core/status.hpp"

namespace ptp {

struct RefSample {
  double x{0.0};  ///< position
  double v{0.0};  ///< velocity
  double a{0.0};  ///< acceleration
};

/// One point-to-point move of eq. 20 (fifth-order polynomial, zero v and a at both ends).
struct Poly5Move {
  double start_time{0.0};  ///< [s]
  double distance{0.0};    ///< s, signed [m]
  double duration{0.015};  ///< T_f > 0 [s]

  [[nodiscard]] Status validate() const noexcept {
    if (!std::isfinite(start_time) || !std::isfinite(distance)) return Status::invalid_parameter;
    if (!(duration > 0.0) || !std::isfinite(duration)) return Status::invalid_parameter;
    return Status::ok;
  }
  /// Contribution of this move at time t (0 before, distance after).
  [[nodiscard]] RefSample at(double t) const noexcept {
    const double u = (t - start_time) / duration;
    if (u <= 0.0) return {};
    if (u >= 1.0) return {distance, 0.0, 0.0};
    const double u2 = u * u, u3 = u2 * u;
    const double s6 = 6.0 * distance;
    return {s6 * (u3 * u2 - 2.5 * u2 * u2 + (5.0 / 3.0) * u3),                 // eq. 20
            s6 * (5.0 * u2 * u2 - 10.0 * u3 + 5.0 * u2) / duration,            // d/dt
            s6 * (20.0 * u3 - 30.0 * u2 + 10.0 * u) / (duration * duration)};  // d2/dt2
  }
  [[nodiscard]] double end_time() const noexcept { return start_time + duration; }
  [[nodiscard]] double peak_velocity() const noexcept { return 1.875 * distance / duration; }
  [[nodiscard]] double peak_acceleration() const noexcept {
    return 5.773502691896258 * distance / (duration * duration);  // 10/sqrt(3)
  }
};

/// A chain of eq. 20 moves from a start position; moves may overlap (they superpose).
template <std::size_t N>
class MoveSequence {
  static_assert(N > 0, "ptp::MoveSequence: capacity N must be at least 1");

 public:
  constexpr explicit MoveSequence(double x0 = 0.0) noexcept : x0_(x0) {}
  /// Append a move; buffer_full when N moves are stored, invalid_parameter for a bad move.
  Status add(const Poly5Move& m) noexcept {
    if (const Status s = m.validate(); is_error(s)) return s;
    if (count_ == N) return Status::buffer_full;
    moves_[count_++] = m;
    return Status::ok;
  }
  /// Append a move to absolute target `to`, starting at `start_time`.
  Status add_to(double to, double start_time, double duration) noexcept {
    return add({start_time, to - final_position(), duration});
  }
  void clear() noexcept { count_ = 0; }
  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] const Poly5Move& move(std::size_t i) const noexcept { return moves_[i < count_ ? i : 0]; }
  [[nodiscard]] double start_position() const noexcept { return x0_; }
  [[nodiscard]] double final_position() const noexcept {
    double x = x0_;
    for (std::size_t i = 0; i < count_; ++i) x += moves_[i].distance;
    return x;
  }
  [[nodiscard]] double end_time() const noexcept {
    double t = 0.0;
    for (std::size_t i = 0; i < count_; ++i) t = moves_[i].end_time() > t ? moves_[i].end_time() : t;
    return t;
  }
  [[nodiscard]] RefSample at(double t) const noexcept {
    RefSample r{x0_, 0.0, 0.0};
    for (std::size_t i = 0; i < count_; ++i) {
      const RefSample m = moves_[i].at(t);
      r.x += m.x;
      r.v += m.v;
      r.a += m.a;
    }
    return r;
  }
  [[nodiscard]] RefSample at_sample(std::int64_t k, double period) const noexcept {
    return at(static_cast<double>(k) * period);
  }

 private:
  std::array<Poly5Move, N> moves_{};
  std::size_t count_{0};
  double x0_{0.0};
};

/// A rest-to-rest move of `distance` within |v| <= max_velocity, |a| <= max_acceleration and
/// |jerk| <= max_jerk (max_jerk 0: no jerk limit, a trapezoidal velocity). The classic seven
/// phases: jerk up, constant acceleration, jerk down, cruise, and the mirror image; phases that
/// a short move cannot reach are left out (the peak velocity or acceleration is then lower).
struct LimitedMove {
  double start_time{0.0};        ///< [s]
  double distance{0.0};          ///< signed [m]
  double max_velocity{0.0};      ///< > 0 [m/s]
  double max_acceleration{0.0};  ///< > 0 [m/s^2]
  double max_jerk{0.0};          ///< >= 0 [m/s^3]; 0 = unlimited (trapezoidal velocity)

  /// One phase of constant jerk: its duration and the state it starts from.
  struct Phase {
    double duration{0.0}, x0{0.0}, v0{0.0}, a0{0.0}, jerk{0.0};
    [[nodiscard]] RefSample at(double tau) const noexcept {
      return {x0 + tau * (v0 + tau * (a0 / 2.0 + tau * jerk / 6.0)), v0 + tau * (a0 + tau * jerk / 2.0),
              a0 + tau * jerk};
    }
  };

  [[nodiscard]] Status validate() const noexcept {
    if (!std::isfinite(start_time) || !std::isfinite(distance)) return Status::invalid_parameter;
    if (!(max_velocity > 0.0) || !std::isfinite(max_velocity)) return Status::invalid_parameter;
    if (!(max_acceleration > 0.0) || !std::isfinite(max_acceleration)) return Status::invalid_parameter;
    if (!(max_jerk >= 0.0) || !std::isfinite(max_jerk)) return Status::invalid_parameter;
    return Status::ok;
  }
  /// The seven phases from rest at 0 (zero durations for the phases the move leaves out).
  [[nodiscard]] std::array<Phase, 7> phases() const noexcept {
    std::array<Phase, 7> ph{};
    const double d = std::fabs(distance), sg = distance < 0.0 ? -1.0 : 1.0;
    if (!(d > 0.0) || is_error(validate())) return ph;
    const double V = max_velocity, A = max_acceleration, J = max_jerk;
    double tj = 0.0, ta = 0.0, v = V, a = A;  // jerk phase, whole acceleration phase, peak v, a
    if (J == 0.0) {                           // trapezoidal
      if (V * V / A > d) v = std::sqrt(d * A);
      ta = v / A;
    } else {
      if (V * J >= A * A) {
        tj = A / J, ta = tj + V / A;
      } else {
        tj = std::sqrt(V / J), ta = 2.0 * tj, a = J * tj;
      }
      if (v * ta > d) {  // the peak velocity is not reached
        tj = A / J;
        v = A * (-tj + std::sqrt(tj * tj + 4.0 * d / A)) / 2.0;
        if (v >= A * tj) {
          ta = tj + v / A, a = A;
        } else {
          tj = std::cbrt(d / (2.0 * J)), ta = 2.0 * tj, a = J * tj, v = J * tj * tj;
        }
      }
    }
    const double tc = std::max(0.0, ta - 2.0 * tj);     // constant acceleration
    const double tv = std::max(0.0, (d - v * ta) / v);  // cruise
    const double Jj = J == 0.0 ? 0.0 : J;
    const std::array<std::array<double, 3>, 7> plan{{{tj, 0.0, Jj},
                                                     {tc, a, 0.0},
                                                     {tj, a, -Jj},
                                                     {tv, 0.0, 0.0},
                                                     {tj, 0.0, -Jj},
                                                     {tc, -a, 0.0},
                                                     {tj, -a, Jj}}};
    RefSample st{};
    for (std::size_t i = 0; i < 7; ++i) {
      ph[i] = {plan[i][0], st.x, st.v, sg * plan[i][1], sg * plan[i][2]};
      st = ph[i].at(ph[i].duration);
      st.v = i == 2 || i == 3 ? sg * v : i == 6 ? 0.0 : st.v;  // the exact plateaus, against drift
    }
    return ph;
  }
  [[nodiscard]] double duration() const noexcept {
    double t = 0.0;
    for (const Phase& p : phases()) t += p.duration;
    return t;
  }
  [[nodiscard]] double end_time() const noexcept { return start_time + duration(); }
  [[nodiscard]] RefSample at(double t) const noexcept {
    double tau = t - start_time;
    if (tau <= 0.0) return {};
    for (const Phase& p : phases()) {
      if (tau < p.duration) return p.at(tau);
      tau -= p.duration;
    }
    return {distance, 0.0, 0.0};
  }
  [[nodiscard]] RefSample at_sample(std::int64_t k, double period) const noexcept {
    return at(static_cast<double>(k) * period);
  }
};

/// x = amplitude sin(2 pi f t + phase) + offset.
struct Sine {
  double amplitude{0.0};
  double frequency{1.0};  ///< [Hz] > 0
  double phase{0.0};      ///< [rad]; pi/2 makes a cosine
  double offset{0.0};

  [[nodiscard]] Status validate() const noexcept {
    if (!std::isfinite(amplitude) || !std::isfinite(phase) || !std::isfinite(offset))
      return Status::invalid_parameter;
    if (!(frequency > 0.0) || !std::isfinite(frequency)) return Status::invalid_parameter;
    return Status::ok;
  }
  [[nodiscard]] RefSample at(double t) const noexcept {
    const double w = 6.283185307179586 * frequency;
    const double th = w * t + phase;
    return {offset + amplitude * std::sin(th), amplitude * w * std::cos(th),
            -amplitude * w * w * std::sin(th)};
  }
  [[nodiscard]] RefSample at_sample(std::int64_t k, double period) const noexcept {
    return at(static_cast<double>(k) * period);
  }
};

/// Symmetric triangle wave: starts at offset - amplitude (phase 0), reaches offset + amplitude
/// at half period. phase in [0, 1) periods shifts it (0.25: starts at the offset, rising).
struct Triangle {
  double amplitude{0.0};
  double period{1.0};  ///< [s] > 0
  double phase{0.0};   ///< fraction of a period
  double offset{0.0};

  [[nodiscard]] Status validate() const noexcept {
    if (!std::isfinite(amplitude) || !std::isfinite(phase) || !std::isfinite(offset))
      return Status::invalid_parameter;
    if (!(period > 0.0) || !std::isfinite(period)) return Status::invalid_parameter;
    return Status::ok;
  }
  [[nodiscard]] RefSample at(double t) const noexcept {
    double u = t / period + phase;
    u -= std::floor(u);  // [0, 1)
    const double slope = 4.0 * amplitude / period;
    if (u < 0.5) return {offset - amplitude + slope * u * period, slope, 0.0};
    return {offset + amplitude - slope * (u - 0.5) * period, -slope, 0.0};
  }
  [[nodiscard]] RefSample at_sample(std::int64_t k, double period_s) const noexcept {
    return at(static_cast<double>(k) * period_s);
  }
};

}  // namespace ptp
