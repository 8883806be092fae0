// SPDX-License-Identifier: MIT
// The demos' `--set prefix.field=value` keys for a block's parameter struct, taken from the
// struct's field list (ptp/core/params.hpp): the same names, units and ranges as the parameter
// reference in docs/blocks.md, so a key cannot drift from the code. Array fields (FIR taps, NCT
// rates) come from a design step and are not settable one element at a time.
#pragma once

#include <ptp/core/params.hpp>

#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "host_io.hpp"

namespace host {

/// Values for some fields of P read from `prefix.<field>` keys (`<field>` for an empty prefix), applied to a
/// struct later (after a design step has filled it in, say). Fields in `owned` belong to the scenario (the
/// loop rate, a gain given as a ratio) and are not read: a key for one of them is reported as unknown.
template <class P>
class FieldKeys {
 public:
  FieldKeys(std::string prefix, std::vector<std::string> owned = {})
      : prefix_(std::move(prefix)), owned_(std::move(owned)) {}

  /// Read every settable field present in ps; false with err naming the key on a bad value.
  bool read(ParamSet& ps, std::string& err) {
    bool ok = true;
    std::size_t i = 0;
    std::apply([&](const auto&... f) { ((ok = ok && read_one(ps, f, i++, err)), ...); }, P::fields());
    return ok;
  }
  /// Copy the fields that were given into p.
  void apply(P& p) const {
    std::size_t i = 0;
    std::apply([&](const auto&... f) { (copy_one(p, f, i++), ...); }, P::fields());
  }
  /// Read and apply at once, then check the whole struct: err names the key of the first field
  /// the block would reject, and the page that lists it (docs/blocks.md, or P::reference_doc).
  bool read_into(ParamSet& ps, P& p, std::string& err) {
    if (!read(ps, err)) return false;
    apply(p);
    const ptp::ErrorInfo e = ptp::check_fields(p);
    if (!ptp::is_error(e.status)) return true;
    std::string doc = std::string("docs/blocks.md, ") + P::block;
    if constexpr (requires { P::reference_doc; }) doc = P::reference_doc;
    err = key_of(e.field) + ": " + ptp::to_string(e.status) + " (see " + doc + ")";
    return false;
  }
  /// The keys that were given (read and applied), for a demo to print what it overrode.
  [[nodiscard]] std::vector<std::string> given() const {
    std::vector<std::string> k, all;
    std::apply([&](const auto&... f) { (all.push_back(key_of(f.name)), ...); }, P::fields());
    for (std::size_t i = 0; i < all.size() && i < given_.size(); ++i)
      if (given_[i]) k.push_back(all[i]);
    return k;
  }
  /// The keys this reader takes, for --help and the docs.
  [[nodiscard]] std::vector<std::string> keys() const {
    std::vector<std::string> k;
    std::apply([&](const auto&... f) { (add_key(k, f), ...); }, P::fields());
    return k;
  }

 private:
  template <class M>
  [[nodiscard]] bool settable(const ptp::Field<P, M>& f) const {
    if constexpr (ptp::detail::is_std_array<M>::value) {
      return false;
    } else {
      for (const auto& o : owned_)
        if (o == f.name) return false;
      return true;
    }
  }
  template <class M>
  bool read_one(ParamSet& ps, const ptp::Field<P, M>& f, std::size_t i, std::string& err) {
    if (given_.size() <= i) given_.resize(i + 1, false);
    if (!settable(f)) return true;
    const std::string key = key_of(f.name);
    if (!ps.has(key)) return true;
    M& v = values_.*(f.member);
    bool ok = false;
    if constexpr (std::is_same_v<M, bool>) {
      ok = ps.get_bool(key, v, err);
    } else if constexpr (std::is_integral_v<M>) {
      ok = ps.get_int(key, v, err);
    } else if constexpr (std::is_enum_v<M>) {  // as its underlying integer; the range check names it
      auto u = static_cast<std::underlying_type_t<M>>(v);
      ok = ps.get_int(key, u, err);
      v = static_cast<M>(u);
    } else if constexpr (std::is_floating_point_v<M>) {
      double d = 0;
      ok = ps.get(key, d, err);
      v = static_cast<M>(d);
    }
    given_[i] = ok;
    return ok;
  }
  template <class M>
  void copy_one(P& p, const ptp::Field<P, M>& f, std::size_t i) const {
    if (i < given_.size() && given_[i]) p.*(f.member) = values_.*(f.member);
  }
  template <class M>
  void add_key(std::vector<std::string>& k, const ptp::Field<P, M>& f) const {
    if (settable(f)) k.push_back(key_of(f.name));
  }

  /// `prefix.name`, or the name alone for an empty prefix (field names that carry their own).
  [[nodiscard]] std::string key_of(const char* name) const {
    return prefix_.empty() ? std::string(name) : prefix_ + "." + name;
  }

  std::string prefix_;
  std::vector<std::string> owned_;
  P values_{};
  std::vector<bool> given_;
};

}  // namespace host
