// SPDX-License-Identifier: MIT
// ptp/loop/loop_input.hpp — the contract between a loop block and the composer: what one control
// sample offers every block (LoopInput) and what a block must offer (the LoopBlock concept).
// A block includes this, not position_loop.hpp: the composer sits above the blocks it composes.
//
//   struct MyBlock { T step(const ptp::LoopInput<T, Q>& in); void reset(); };   // examples/10
//
// Interrupt: everything here is data and a concept (nothing to call).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <concepts>

#include "../core/scalar.hpp"

namespace ptp {

/// What one control sample offers every block: nothing that depends on where the axis is.
/// `queue` holds the reference around the current sample (its increments and positions), see
/// LookaheadQueue.
template <Scalar T, class Q>
struct LoopInput {
  T error{};     ///< e(k) = x_r(k) - x(k), formed in integers, in the loop's position unit
  T ref_rate{};  ///< d(k) * rate_scale, the velocity's unit (0 unless the queue has Past >= 2)
  T velocity{};  ///< measured velocity (0 when the loop is stepped without one)
  T u_prev{};    ///< the loop's command of the previous sample (0 after reset)
  const Q* queue{nullptr};
};

/// A loop block: `step(LoopInput)` returns its share of the command, `reset()` forgets its state.
template <class B, class T, class Q>
concept LoopBlock = requires(B b, const LoopInput<T, Q>& in) {
  { b.step(in) } -> std::same_as<T>;
  b.reset();
};

}  // namespace ptp
