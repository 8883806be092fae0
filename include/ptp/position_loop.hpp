// ptp/position_loop.hpp — composing blocks into one position loop by static polymorphism.
//
// Every loop block sees the same per-sample input and returns its share of the command:
//
//   struct Block { T step(const LoopInput<T, Q>&); void reset(); };
//
// PositionLoop<T, Q, Blocks...> sums the outputs of its blocks in one step(). There is no
// virtual call and no function pointer: the compiler sees the whole loop and inlines it.
//   P + ILC:        PositionLoop<T, Q, PControl<T>, Ilc<T, N>>
//   P + FIR + SMC:  PositionLoop<T, Q, PControl<T>, Fir<T, N1, N2>, SlidingMode<T>>
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <utility>

#include "scalar.hpp"
#include "sensor_guard.hpp"
#include "status.hpp"

namespace ptp {

/// What one control sample offers every block. `queue` holds the reference around the current
/// sample (x_r(k - past + 1) ... x_r(k + future)), see LookaheadQueue.
template <Scalar T, class Q>
struct LoopInput {
  T x_ref{};   ///< x_r(k)
  T x_meas{};  ///< x(k), measured
  T error{};   ///< e(k) = x_r(k) - x(k)
  const Q* queue{nullptr};
};

template <class B, class T, class Q>
concept LoopBlock = requires(B b, const LoopInput<T, Q>& in) {
  { b.step(in) } -> std::same_as<T>;
  b.reset();
};

template <Scalar T, class Q, class... Blocks>
requires(LoopBlock<Blocks, T, Q>&&...) class PositionLoop {
 public:
  PositionLoop() = default;
  explicit PositionLoop(Blocks... b) : blocks_(std::move(b)...) {}

  /// One control sample: e = x_r - x, u = sum of the blocks' outputs.
  T step(const Q& queue, T x_meas) noexcept {
    const T xr = queue.current();
    last_.x_ref = xr;
    last_.x_meas = x_meas;
    last_.error = xr - x_meas;
    last_.queue = &queue;
    return std::apply([this](auto&... b) { return (T{} + ... + b.step(last_)); }, blocks_);
  }
  void reset() noexcept {
    std::apply([](auto&... b) { (b.reset(), ...); }, blocks_);
    faulted_ = false;
  }

  /// A sample from a raw sensor reading, checked by `guard` first (NaN, Inf, absurd values,
  /// jumps). On a fault no block is stepped — every stored state stays as it was — the step
  /// returns `safe` and *status is sensor_fault. The first good sample after a fault resyncs the
  /// blocks that difference their inputs (they would otherwise see the whole outage as one step).
  T step_guarded(const Q& queue, double raw, SensorGuard& guard, Status* status, T safe = T{}) noexcept {
    const Status s = guard.check(raw);
    if (status != nullptr) *status = s;
    if (is_error(s)) {
      faulted_ = true;
      std::apply([](auto&... b) { (fault_one(b), ...); }, blocks_);  // time-indexed blocks advance
      return safe;
    }
    if (faulted_) {
      resync();
      faulted_ = false;
    }
    return step(queue, from_double<T>(raw));
  }
  /// Let differencing blocks restart their differences (blocks without resync() are untouched).
  void resync() noexcept {
    std::apply([](auto&... b) { (resync_one(b), ...); }, blocks_);
  }
  template <std::size_t I>
  [[nodiscard]] auto& block() noexcept {
    return std::get<I>(blocks_);
  }
  template <std::size_t I>
  [[nodiscard]] const auto& block() const noexcept {
    return std::get<I>(blocks_);
  }
  [[nodiscard]] const LoopInput<T, Q>& last_input() const noexcept { return last_; }

 private:
  template <class B>
  static void resync_one(B& b) noexcept {
    if constexpr (requires { b.resync(); }) b.resync();
  }
  template <class B>
  static void fault_one(B& b) noexcept {
    if constexpr (requires { b.on_sensor_fault(); }) b.on_sensor_fault();
  }

  std::tuple<Blocks...> blocks_{};
  LoopInput<T, Q> last_{};
  bool faulted_{false};
};

}  // namespace ptp
