// SPDX-License-Identifier: MIT
// ptp/loop/position_loop.hpp — composing blocks into one position loop by static polymorphism.
//
// Every loop block sees the same per-sample input and returns its share of the command:
//
//   struct Block { T step(const LoopInput<T, Q>&); void reset(); };
//
// PositionLoop<T, Q, Blocks...> sums the outputs of its blocks in one step(). There is no
// virtual call and no function pointer: the compiler sees the whole loop and inlines it. The
// input carries what any block of either paper needs, so one composer builds them all:
//   P + ILC:        PositionLoop<T, Q, PControl<T>, Ilc<T, N>>
//   P + FIR + SMC:  PositionLoop<T, Q, PControl<T>, Fir<T, N1, N2>, SlidingMode<T>>
//   CM-NCTF:        PositionLoop<T, Q, NctfController<T, M>>            (+ a user block, e.g. a DOB)
//   PI-D:           PositionLoop<T, Q, PidAntiWindup<T>>
// Blocks are reached by type (loop.get<PControl<T>>()) or by position (loop.block<0>()).
//
// Positions: step() takes the measured position as a ptp::Position (integer counts). The error
// e = x_r(k) - x is formed exactly in integers by the queue and converted once to T; the
// reference rate is the queue's increment d(k) times rate_scale. No block sees where the axis is
// (docs/blocks.md, "Positions"). An error T cannot hold (a fixed-point T) saturates and is
// reported: the error hook hears out_of_range, saturations() counts it, step_guarded's status
// says it.
//
// Interrupt: step(), step_guarded(), fault_step(), resync(), reset(), output(), get<>()/block<>(),
// ready(), adopt(). Thread level: set_params(), coefficients() (a copy of every block's set).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <utility>

#include "../axis/position.hpp"
#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../machine/sensor_guard.hpp"
#include "loop_input.hpp"

namespace ptp {

/// Parameters of PositionLoop.
struct PositionLoopParams {
  double rate_scale{1.0};  ///< samples per velocity time unit: ref_rate = dx_r per sample * rate_scale

  static constexpr const char* block = "PositionLoop";

  static constexpr const char* summary =
      "`ptp/loop/position_loop.hpp`: blocks composed into one position loop by static polymorphism.";
  static constexpr const char* reference_note =  // docs/blocks.md, under the table's title
      "Optional: the default rate_scale is 1.";
  static constexpr auto fields() noexcept {
    return std::tuple{field("rate_scale", &PositionLoopParams::rate_scale, "samples/t",
                            "reference rate = dx_r per sample times this (paper 2: 5 per ms at 5 kHz)")
                          .greater_than(0)
                          .at_most(max_coefficient)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

namespace detail {
/// A block without run-time coefficients (a user's block): nothing to hand over.
struct NoCoefficients {
  [[nodiscard]] constexpr bool valid() const noexcept { return true; }
};
template <class B>
struct block_coefficients {
  using type = NoCoefficients;
};
template <class B>
requires requires { typename B::Coefficients; }
struct block_coefficients<B> {
  using type = typename B::Coefficients;
};
// the loop's own words: where it keeps them (PositionLoop::words_first)
template <class T>
struct LoopWords {
  T rate_scale{one<T>()};
  T u{};
  std::uint32_t saturations{0};
  bool faulted{false};
};
template <class T, bool Here>
struct MaybeLoopWords {
  LoopWords<T> w{};
};
template <class T>
struct MaybeLoopWords<T, false> {};
}  // namespace detail

template <Scalar T, class Q, class... Blocks>
requires(LoopBlock<Blocks, T, Q>&&...) class PositionLoop {
 public:
  using Params = PositionLoopParams;
  /// The whole loop's coefficients: its rate scale and each block's set, in the blocks' order
  /// (coefficients.hpp). A block without Coefficients (a user's) contributes nothing.
  struct Values {
    T rate_scale{one<T>()};
    CoefficientSets<typename detail::block_coefficients<Blocks>::type...> blocks{};
  };
  using Coefficients = CoefficientSet<Values>;

  PositionLoop() = default;
  explicit PositionLoop(Blocks... b) : blocks_(std::move(b)...) {}

  /// The loop's own parameters (the blocks have theirs). Optional: the default rate_scale is 1.
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status))
      e = check_representable<T, Params>(std::array<Converted, 1>{{{"rate_scale", p.rate_scale}}});
    if (is_error(e.status)) return diag_.reject(e);
    w().rate_scale = from_double<T>(p.rate_scale);
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  /// True when every block that can be configured is (each block's ready()): a loop with a block
  /// left unconfigured steps that block's zero coefficients. Interrupt or thread level.
  [[nodiscard]] constexpr bool ready() const noexcept {
    return std::apply([](const auto&... b) { return (ready_one(b) && ...); }, blocks_);
  }

  /// Every block's coefficients, for a live loop's adopt(): valid when the loop is ready().
  /// Thread level (a copy of every block's set; O(size)).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept {
    Values v;
    v.rate_scale = w().rate_scale;
    fill_sets(v.blocks, std::index_sequence_for<Blocks...>{});
    return detail::stamp(v, ready());
  }
  /// Switch every block to its set in `c` at one sample boundary (never a mix of old and new:
  /// a valid set holds a valid set for every block, so each block's adopt() succeeds), keeping
  /// every block's state; each block's adopt() says what is bumpless. O(size), no double math.
  /// A block whose law is adopted at thread level (Ilc<..., ilc::Background>: its learning runs
  /// in the main loop) is left alone: adopt its set, c.data().blocks.get<I>(), from there.
  /// Status::not_ready for a set that no ready loop produced (nothing changes). Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    if (!c.valid()) return report(Status::not_ready, "PositionLoop::adopt");
    w().rate_scale = c.data().rate_scale;
    adopt_all(c.data().blocks, std::index_sequence_for<Blocks...>{});
    return Status::ok;
  }

  /// One control sample: e = x_r(k) - x, u = sum of the blocks' outputs. `velocity` is the
  /// measured velocity for the blocks that use one (NCTF, PI-D, a disturbance observer), in the
  /// rate's unit (see PositionRate).
  [[gnu::always_inline]] T step(const Q& queue, Position x_meas, T velocity = T{}) noexcept {
    // a local input: after inlining, whatever no block reads (the rate for paper 1's blocks, the
    // queue pointer for NCTF) is never computed
    LoopInput<T, Q> in;
    bool saturated = false;
    in.error = queue.error(x_meas, saturated);
    if constexpr (Q::past >= 2) in.ref_rate = queue.increment(0) * w().rate_scale;
    in.velocity = velocity;
    in.u_prev = w().u;
    in.queue = &queue;
    if (saturated) [[unlikely]]
      (void)detail::report_saturated(w().saturations, "PositionLoop::step", "error");
    w().u = sum_of_steps(in, std::index_sequence_for<Blocks...>{});
    return w().u;
  }
  constexpr void reset() noexcept {
    std::apply([](auto&... b) { (b.reset(), ...); }, blocks_);
    w().faulted = false;
    w().u = T{};
  }
  /// Samples whose error T could not hold (saturated and reported).
  [[nodiscard]] constexpr std::uint32_t saturations() const noexcept { return w().saturations; }
  /// The command of the last step.
  [[nodiscard]] T output() const noexcept { return w().u; }

  /// A sample from a sensor reading checked by `guard` first (a reading the sensor flags as
  /// invalid, a jump, a position outside the travel). On a fault no block is stepped — every
  /// stored state stays as it was — the step returns `safe` and *status is sensor_fault (see
  /// fault_step). The first good sample after a fault resyncs the blocks that difference their
  /// inputs (they would otherwise see the whole outage as one step). *status is out_of_range for
  /// a sample whose error T could not hold (the step ran on the saturated error).
  T step_guarded(const Q& queue, Position x, SensorGuard& guard, Status* status, T safe = T{},
                 T velocity = T{}, bool valid = true) noexcept {
    const Status s = guard.check(x, valid);
    if (is_error(s)) {
      if (status != nullptr) *status = s;
      return fault_step(safe);
    }
    if (w().faulted) {
      resync();
      w().faulted = false;
    }
    const std::uint32_t before = w().saturations;
    const T u = step(queue, x, velocity);
    if (status != nullptr) *status = w().saturations != before ? Status::out_of_range : Status::ok;
    return u;
  }
  /// A sample without a usable measurement: no block is stepped (the time-indexed ones, the ILC,
  /// advance), the axis gets `safe`, and the next step resyncs the differencing blocks.
  T fault_step(T safe = T{}) noexcept {
    w().faulted = true;
    std::apply([](auto&... b) { (fault_one(b), ...); }, blocks_);
    w().u = safe;  // what the axis got: the next sample's u_prev
    return safe;
  }
  /// Let differencing blocks restart their differences (blocks without resync() are untouched).
  void resync() noexcept {
    std::apply([](auto&... b) { (resync_one(b), ...); }, blocks_);
  }
  /// A block by its type (when the type occurs once in the loop).
  template <class B>
  [[nodiscard]] constexpr B& get() noexcept {
    return std::get<B>(blocks_);
  }
  template <class B>
  [[nodiscard]] constexpr const B& get() const noexcept {
    return std::get<B>(blocks_);
  }
  template <std::size_t I>
  [[nodiscard]] constexpr auto& block() noexcept {
    return std::get<I>(blocks_);
  }
  template <std::size_t I>
  [[nodiscard]] constexpr const auto& block() const noexcept {
    return std::get<I>(blocks_);
  }

 private:
  // The blocks' outputs summed in their order, as one fold the compiler sees whole: through
  // std::apply's invoke layers Clang 14 left the blocks' steps in a call of their own. The sum
  // starts from the first output, not from 0: 0 + x is not x for x = -0, so the compiler keeps
  // that add.
  template <std::size_t I0, std::size_t... I>
  [[gnu::always_inline]] T sum_of_steps(const LoopInput<T, Q>& in, std::index_sequence<I0, I...>) noexcept {
    T sum = std::get<I0>(blocks_).step(in);
    ((sum = sum + std::get<I>(blocks_).step(in)), ...);
    return sum;
  }
  [[gnu::always_inline]] T sum_of_steps(const LoopInput<T, Q>&, std::index_sequence<>) noexcept {
    return T{};
  }

  template <class B>
  static constexpr bool ready_one(const B& b) noexcept {
    if constexpr (requires { b.ready(); })
      return b.ready();
    else
      return true;
  }
  template <class B>
  static constexpr auto coefficients_of(const B& b) noexcept {
    if constexpr (requires { typename B::Coefficients; })
      return b.coefficients();
    else
      return detail::NoCoefficients{};
  }
  using Sets = CoefficientSets<typename detail::block_coefficients<Blocks>::type...>;
  template <std::size_t... I>
  constexpr void fill_sets(Sets& sets, std::index_sequence<I...>) const noexcept {
    ((sets.template get<I>() = coefficients_of(std::get<I>(blocks_))), ...);
  }
  template <std::size_t... I>
  constexpr void adopt_all(const Sets& sets, std::index_sequence<I...>) noexcept {
    (adopt_one(std::get<I>(blocks_), sets.template get<I>()), ...);
  }
  template <class B, class C>
  static constexpr void adopt_one(B& b, const C& c) noexcept {
    if constexpr (requires { b.adopt(c); } && !thread_level_adopt<B>) (void)b.adopt(c);
  }
  template <class B>
  static constexpr bool thread_level_adopt = [] {
    if constexpr (requires { B::adopt_at_thread_level; })
      return B::adopt_at_thread_level;
    else
      return false;
  }();
  template <class B>
  static void resync_one(B& b) noexcept {
    if constexpr (requires { b.resync(); }) b.resync();
  }
  template <class B>
  static void fault_one(B& b) noexcept {
    if constexpr (requires { b.on_sensor_fault(); }) b.on_sensor_fault();
  }

  // The loop's own words follow the blocks, unless the blocks are big (an NCT table): then they
  // come first, within a VLDR's reach (1020 B) of the loop's address (CM-NCTF in its loop on
  // M4F: 98.4 -> 96.4). Always first would move small blocks' words out of the M0+'s shorter
  // reach (ours: 1230.1 -> 1241.5).
  static constexpr bool words_first = sizeof(std::tuple<Blocks...>) > 512;
  [[no_unique_address]] detail::MaybeLoopWords<T, words_first> head_{};
  std::tuple<Blocks...> blocks_{};
  [[no_unique_address]] detail::MaybeLoopWords<T, !words_first> tail_{};
  ParamDiagnostics diag_{};
  constexpr detail::LoopWords<T>& w() noexcept {
    if constexpr (words_first)
      return head_.w;
    else
      return tail_.w;
  }
  constexpr const detail::LoopWords<T>& w() const noexcept {
    if constexpr (words_first)
      return head_.w;
    else
      return tail_.w;
  }
};

}  // namespace ptp
