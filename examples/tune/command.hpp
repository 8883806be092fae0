// SPDX-License-Identifier: MIT
// What every ptp_tune subcommand shares: its entry in the table of subcommands, the options of one
// run (checked, never silently ignored), the machine description, and what the run writes.
// A subcommand is one file (cmd_<name>.cpp): it computes with tune_lib.hpp, then formats its
// header and report; ptp_tune.cpp parses, dispatches and writes.
#pragma once

#include <ptp/core/status.hpp>

#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "csv.hpp"

namespace tune {

/// A run that stops: ptp_tune prints "ptp_tune SUB: message" and exits with `status` (docs/tuning.md:
/// 2 bad input, 3 a result no block accepts or a design that misses its targets). Nothing is written.
struct Stop {
  int status;
  std::string message;
};

/// The options of one run (`--name value`), read with their checks: a number that is missing where
/// required, not a number, or out of its range stops the run with status 2.
class Options {
 public:
  explicit Options(std::map<std::string, std::string> values) : v_(std::move(values)) {}
  [[nodiscard]] bool has(const std::string& k) const { return v_.count(k) > 0; }
  [[nodiscard]] std::string str(const std::string& k) const { return has(k) ? v_.at(k) : ""; }
  void set_default(const std::string& k, const std::string& value) { v_.emplace(k, value); }
  [[nodiscard]] const std::map<std::string, std::string>& all() const { return v_; }

  [[nodiscard]] double num(const char* k, double def, bool required = false) const;
  /// A number within [lo, hi], checked before any conversion (a whole number where `whole`).
  [[nodiscard]] double ranged(const char* k, double def, double lo, double hi, bool whole = false,
                              bool required = false) const;
  [[nodiscard]] long whole(const char* k, long def, long lo, long hi) const;

 private:
  std::map<std::string, std::string> v_;
};

/// What --machine FILE gives (docs/machine.md): the loop rate and the smallest current limit.
struct Machine {
  double rate_hz = 0.0;          // 0: no machine given
  double current_limit_a = 0.0;  // 0: none in the file
  std::string rate_where;        // "FILE:line" of loop.rate_hz, for a contradiction's message
};

/// What a run writes: a header and its report (with the plot's CSV), or, for decode, a plain text.
struct Output {
  explicit Output(const std::string& title) : header(title) {}
  Header header;
  std::string report, plot;
  std::string text;  // when not empty: written to --out as it is (decode's CSV, frf's table), no header
};

/// One run: its options, the machine, the --in table (read with the command's columns) and output.
struct Run {
  std::string in;
  Options& opt;
  const Machine& machine;
  const Table& table;
  Output& out;
};

/// A subcommand: its name and help, the options it takes beyond --in --out --report --machine, the
/// columns its --in CSV must have (none: the command reads --in itself), and what it does.
struct Command {
  const char* name;
  const char* help;
  std::vector<std::string> options;
  std::vector<std::string> columns;
  void (*run)(Run&);
};

const Command& nct_command();
const Command& pi_command();
const Command& ilc_command();
const Command& fir_command();
const Command& decode_command();
const Command& ff_command();
const Command& frf_command();

/// "%.10g": the figures of reports and CSV files.
std::string fmt(double v);
/// "%g": the figures of messages.
std::string fmt_g(double v);
/// The values joined by `sep`: numbers with fmt, strings as they are (a header's arrays, CSV rows).
template <class Range>
std::string join(const Range& values, const char* sep = ", ") {
  std::string s;
  bool first = true;
  for (const auto& v : values) {
    if (!first) s += sep;
    first = false;
    if constexpr (std::is_convertible_v<decltype(v), std::string>)
      s += v;
    else
      s += fmt(static_cast<double>(v));
  }
  return s;
}
/// A Stop with status 3 for a result the block refuses (`what`: what was checked).
Stop untrusted(const char* what, const ptp::ErrorInfo& e);
/// A Stop with status 3 for values beyond what a block accepts.
Stop untrusted_value(const char* what, double a, double b);

}  // namespace tune
