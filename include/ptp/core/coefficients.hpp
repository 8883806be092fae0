// SPDX-License-Identifier: MIT
// ptp/core/coefficients.hpp — the one run-time retune mechanism: a block's scalar-typed coefficients,
// prepared at thread level and adopted by the live block at a sample boundary.
//
//   main loop (thread level)                     control interrupt
//   staging.set_params(p);   // design math      Block::Coefficients c;
//   box.stage() = staging.coefficients();        if (box.take(c)) live.adopt(c);
//   box.publish();                               u = live.step(...);
//
// Every block and PositionLoop has `using Coefficients = CoefficientSet<...>`, `coefficients()`
// and `adopt()`. A set holds T values (and integers) only: adopt() copies it in O(size) with no
// double arithmetic, keeps the block's state, and makes the change bumpless where the block's
// structure allows (each block's adopt() says what it keeps). ptp::Mailbox carries a set from the
// main loop to the interrupt without a mix of two sets. Copying a whole staged block instead
// would also copy the staging instance's state (a SlidingMode's previous sample, an ILC's memory).
//
// Only a configured block stamps a set valid; adopt() refuses any other with Status::not_ready and
// changes nothing. A default-constructed set is not valid.
//
// coefficients(): thread level or interrupt (a copy). adopt(): interrupt (or wherever step() is
// called), O(size).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cstddef>
#include <tuple>
#include <utility>

#include "status.hpp"

namespace ptp {

template <class Data>
class CoefficientSet;

namespace detail {
template <class Data>
[[nodiscard]] constexpr CoefficientSet<Data> stamp(const Data& d, bool valid) noexcept;
}  // namespace detail

/// The coefficients of one parameter set of a block, in its scalar type. Readable (for a log or
/// a comparison), stamped valid only by the block that computed them.
template <class Data>
class CoefficientSet {
 public:
  constexpr CoefficientSet() = default;
  /// True when a configured block produced this set (adopt() takes only such a set).
  [[nodiscard]] constexpr bool valid() const noexcept { return valid_; }
  /// The coefficients themselves, as the producing block computed them.
  [[nodiscard]] constexpr const Data& data() const noexcept { return data_; }

 private:
  friend constexpr CoefficientSet detail::stamp<Data>(const Data&, bool) noexcept;
  Data data_{};
  bool valid_{false};
};

namespace detail {
/// For blocks: a set of `d`, valid when the block is configured.
template <class Data>
[[nodiscard]] constexpr CoefficientSet<Data> stamp(const Data& d, bool valid) noexcept {
  CoefficientSet<Data> c;
  c.data_ = d;
  c.valid_ = valid;
  return c;
}
/// The adopt() of a block that keeps its coefficients as one Values member: copy a valid set,
/// or refuse it with not_ready (reported as `where`) and change nothing.
template <class Data>
constexpr Status adopt_values(Data& into, bool& ready, const CoefficientSet<Data>& c,
                              const char* where) noexcept {
  if (!c.valid()) return report(Status::not_ready, where);
  into = c.data();
  ready = true;
  return Status::ok;
}
template <std::size_t I, class C>
struct SetLeaf {
  C value{};
};
template <class Seq, class... Cs>
struct SetsBase;
template <std::size_t... I, class... Cs>
struct SetsBase<std::index_sequence<I...>, Cs...> : SetLeaf<I, Cs>... {};
}  // namespace detail

/// The sets of several blocks side by side (a PositionLoop's): an aggregate, trivially copyable
/// when each set is (std::tuple is not), so that a Mailbox can carry it.
template <class... Cs>
struct CoefficientSets : detail::SetsBase<std::index_sequence_for<Cs...>, Cs...> {
  static constexpr std::size_t size = sizeof...(Cs);
  template <std::size_t I>
  using type = std::tuple_element_t<I, std::tuple<Cs...>>;
  template <std::size_t I>
  [[nodiscard]] constexpr const type<I>& get() const noexcept {
    return static_cast<const detail::SetLeaf<I, type<I>>&>(*this).value;
  }
  template <std::size_t I>
  [[nodiscard]] constexpr type<I>& get() noexcept {
    return static_cast<detail::SetLeaf<I, type<I>>&>(*this).value;
  }
  /// f(set) for each set in order.
  template <class F>
  constexpr void for_each(F&& f) const {
    [&]<std::size_t... I>(std::index_sequence<I...>) { (f(get<I>()), ...); }
    (std::index_sequence_for<Cs...>{});
  }
};

}  // namespace ptp
