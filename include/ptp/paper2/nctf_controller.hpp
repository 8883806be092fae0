// SPDX-License-Identifier: MIT
// ptp/paper2/nctf_controller.hpp — NCTF and Continuous Motion NCTF controllers of paper 2 (Figs. 3-5).
//
//   e   = x_r - x
//   u_p = (actual error rate) - NCT(e)        NCT: the phase-plane lookup (ptp/paper2/nct_table.hpp)
//         actual error rate = -dx             Conventional (Fig. 3)
//                           = dx_r - dx       Continuous Motion (Fig. 4): adds the reference rate
//   u   = notch(PI_freeze(u_p))               eq. 1 integrator, conditional notch (eq. 6)
//
// One template, the variant a policy: NctfController<T, M, nctf::ContinuousMotion>. With
// dx_r = 0 both are the same law (paper: identical for PTP positioning). dx is the measured
// velocity (paper 2: from the motor encoder, see PositionRate), dx_r the reference rate. The
// block takes the error e, not the positions: in a PositionLoop the queue forms it in integers
// (LookaheadQueue::error), as it forms the rate from the reference's increment.
//
// Interrupt: step(), reset(), the accessors. set_params: thread level.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>
#include <cstddef>

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../loop/loop_input.hpp"
#include "conditional_notch.hpp"
#include "nct_table.hpp"
#include "pi_freeze.hpp"

namespace ptp {

namespace nctf {
struct Conventional {
  template <class T>
  [[nodiscard]] static constexpr T error_rate(T /*ref_rate*/, T velocity) noexcept {
    return -velocity;
  }
};
struct ContinuousMotion {
  template <class T>
  [[nodiscard]] static constexpr T error_rate(T ref_rate, T velocity) noexcept {
    return ref_rate - velocity;
  }
};
}  // namespace nctf

/// Parameters of NctfController: one set for every scalar type and both variants. The units
/// are those of its parts (NctTableParams, PiFreezeParams, ConditionalNotchParams).
template <std::size_t M>
struct NctfControllerParams {
  NctTableParams<M> nct{};
  PiFreezeParams pi{};
  ConditionalNotchParams notch{};  ///< used when use_notch
  bool use_notch{false};

  static constexpr const char* block = "NctfController";

  static constexpr const char* summary =
      "`ptp/paper2/nctf_controller.hpp`: the NCTF and Continuous Motion NCTF controllers (paper 2, Figs. "
      "3-5).";
  static constexpr const char* reference_args = "<M>";  // docs/blocks.md's table title
  static constexpr const char* reference_note =         // docs/blocks.md, under the table's title
      "Also holds `nct` (NctTableParams<M>), `pi` (PiFreezeParams) and `notch`\n"
      "(ConditionalNotchParams); the notch runs at the PI's `sample_rate_hz`.";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("use_notch", &NctfControllerParams::use_notch, "", "run the conditional notch (eq. 6)")};
  }
  /// The first failing part names its own block (NctTable, PiFreeze, ConditionalNotch) and field.
  [[nodiscard]] constexpr ErrorInfo check() const noexcept {
    ErrorInfo e = nct.check();
    if (is_ok(e.status)) e = pi.check();
    if (is_ok(e.status) && use_notch) e = notch.check();
    if (is_ok(e.status) && use_notch && notch.sample_rate_hz != pi.sample_rate_hz)
      e = field_error<ConditionalNotchParams>(Status::inconsistent, "sample_rate_hz");  // one loop rate
    return e;
  }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params is safe mid-run: the NCT is replaced, the PI keeps its integral output (PiFreeze),
/// and the notch is redesigned (and reset) only when its parameters changed.
template <Scalar T, std::size_t M, class Variant = nctf::ContinuousMotion>
class NctfController {
 public:
  using Nct = NctTable<T, M>;
  using Pi = PiFreeze<T>;
  using Notch = ConditionalNotch<T>;
  using Params = NctfControllerParams<M>;
  /// What set_params computes: its parts' sets (coefficients.hpp). The notch's is not valid
  /// when no notch was configured.
  struct Values {
    typename Pi::Coefficients pi{};
    typename Nct::Coefficients nct{};
    typename Notch::Coefficients notch{};
    bool use_notch{false};
  };
  using Coefficients = CoefficientSet<Values>;

  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_error(e.status)) return diag_.reject(e);
    // every part is tried on a copy first: a set that one scalar type cannot hold changes nothing
    Nct nct;
    Pi pi = pi_;
    Notch notch = notch_;
    const bool notch_changed = p.use_notch && !(notch_set_ && p.notch == notch_params_);
    const Status sn = nct.set_params(p.nct);
    if (is_error(sn)) return diag_.reject(nct.last_error());
    const Status sp = pi.set_params(p.pi);
    if (is_error(sp)) return diag_.reject(pi.last_error());
    Status s = worst(e.status, worst(sn, sp));
    if (notch_changed) {
      const Status so = notch.set_params(p.notch);
      if (is_error(so)) return diag_.reject(notch.last_error());
      s = worst(s, so);
      notch_params_ = p.notch;
      notch_set_ = true;
    }
    nct_ = nct;
    pi_ = pi;
    notch_ = notch;
    use_notch_ = p.use_notch;
    ready_ = true;
    diag_.accept();
    return s;
  }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  constexpr void reset() noexcept {
    pi_.reset();
    notch_.reset();
    up_ = out_ = T{};
  }

  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept {
    return detail::stamp(Values{pi_.coefficients(), nct_.coefficients(), notch_.coefficients(), use_notch_},
                         ready_);
  }
  /// Switch to `c` between two samples, O(M): the PI bumplessly (its integral is preloaded so the
  /// last command is kept, PiFreeze::adopt), the table, and the notch as ConditionalNotch::adopt
  /// does (an active notch fades out and comes back with the new filter). A set that turns the
  /// notch off while it is active or fading ends its correction at once. Status::not_ready for a
  /// set no configured controller produced (nothing changes). Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    if (!c.valid()) return report(Status::not_ready, "NctfController::adopt");
    const Values& k = c.data();
    (void)pi_.adopt(k.pi);  // valid: a configured controller's parts are
    (void)nct_.adopt(k.nct);
    if (k.notch.valid()) {
      (void)notch_.adopt(k.notch);
      notch_set_ = false;  // a later set_params designs its notch again
    }
    if (use_notch_ && !k.use_notch) notch_.reset();
    use_notch_ = k.use_notch;
    ready_ = true;
    return Status::ok;
  }

  /// As a block of a PositionLoop: the reference rate and the velocity come with the input.
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(in.error, in.ref_rate, in.velocity);
  }
  /// One sample: the error e = x_r - x, the reference rate, the measured velocity -> current.
  [[nodiscard]] T step(T e, T ref_rate, T velocity) noexcept {
    up_ = Variant::error_rate(ref_rate, velocity) - nct_.rate(e);
    const T u = pi_.step(up_);
    // u is saturated to +-u_s; so is what an active notch makes of it (a filter overshoots)
    out_ = use_notch_ ? notch_.template step_bounded<true>(u, e, ref_rate, pi_.output_limit()) : u;
    return out_;
  }

  [[nodiscard]] T nct_deviation() const noexcept { return up_; }
  /// The output of the last step (the current command).
  [[nodiscard]] T output() const noexcept { return out_; }
  [[nodiscard]] const Nct& nct() const noexcept { return nct_; }
  [[nodiscard]] const Pi& pi() const noexcept { return pi_; }
  [[nodiscard]] const Notch& notch() const noexcept { return notch_; }
  [[nodiscard]] Pi& pi() noexcept { return pi_; }

 private:
  // what step() touches first and the table last: vldr reaches +-1020 bytes from one base, and
  // a table of 256 floats alone is 1028
  T up_{};
  T out_{};
  bool use_notch_{false};
  Pi pi_{};
  Notch notch_{};
  Nct nct_{};
  ConditionalNotchParams notch_params_{};
  bool notch_set_{false};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
