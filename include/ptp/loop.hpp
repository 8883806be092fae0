// ptp/loop.hpp — composing blocks into one position loop by static polymorphism.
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

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <utility>

#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

/// What one control sample offers every block. `queue` holds the reference around the current
/// sample (x_r(k - past + 1) ... x_r(k + future)), see LookaheadQueue.
template <Scalar T, class Q>
struct LoopInput {
  T x_ref{};      ///< x_r(k)
  T x_meas{};     ///< x(k), measured
  T error{};      ///< e(k) = x_r(k) - x(k)
  const Q* queue{nullptr};
};

template <class B, class T, class Q>
concept LoopBlock = requires(B b, const LoopInput<T, Q>& in) {
  { b.step(in) } -> std::same_as<T>;
  b.reset();
};

template <Scalar T, class Q, class... Blocks>
  requires(LoopBlock<Blocks, T, Q> && ...)
class PositionLoop {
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
  std::tuple<Blocks...> blocks_{};
  LoopInput<T, Q> last_{};
};

}  // namespace ptp
