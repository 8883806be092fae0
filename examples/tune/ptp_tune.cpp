// SPDX-License-Identifier: MIT
// ptp_tune — from logs recorded on a machine to a ready-to-include header of constexpr
// parameters and a short report (docs/tuning.md).
//
//   ptp_tune nct --in step.csv  --out nct.hpp [--report R.md] [--chord 50]
//   ptp_tune pi  --in sweep.csv --out pi.hpp  [--report R.md] --K k --alpha a --us A [--zeta 2] [--margin 4]
//   ptp_tune ilc --in frf.csv   --out ilc.hpp [--report R.md] --kp kp [--period 0.001] [--max-tau 10]
//                [--move D --move-s T [--pre-roll-s 0.02] [--cycle-s T] [--move-tol E] [--settle-tol E]
//                [--warm-cycles 40]]
//   ptp_tune fir --in cycle.csv --out fir.hpp [--report R.md] [--n1 3] [--n2max 6] [--n2 N] [--from k]
//                [--to k] [--validate other.csv [--n1max N] [--val-from k] [--val-to k]]
//   ptp_tune ff  --in cycle.csv --out ff.hpp  [--report R.md] [--also other_speed.csv] [--n1 10] [--n2 8]
//                [--tail-corner 50] [--period 0.001] [--friction-band 1] [--ridge 1e-6] [--validate
//                other.csv] [--places at4mm.csv,at8mm.csv,... --ripple-pitch P]
//   ptp_tune decode --in stream.bin --out log.csv [--table N]   (ptp/runtime/log_frame.hpp frames, e.g. a
//   UART capture)
//
// --machine FILE (every subcommand): the machine description of docs/machine.md. Its loop.rate_hz
// is checked against a log's sample period (nct) and is the default --period (ilc); its
// plant[.x|.y].current_limit is the default --us (pi). A contradiction names both.
// A malformed file gets a message with its line and column, exit status 2, and nothing is written.
//
// This file parses the options, reads the machine and the --in table, dispatches to the subcommand
// (one file each: cmd_nct.cpp, cmd_pi.cpp, cmd_ilc.cpp, cmd_fir.cpp, cmd_ff.cpp, cmd_decode.cpp) and
// writes what it returns. A subcommand computes with tune_lib.hpp and formats its own report.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "../common/host_io.hpp"
#include "../common/machine.hpp"
#include "command.hpp"

namespace {

// The table of subcommands, in the order the usage line names them.
const tune::Command* const kCommands[] = {&tune::nct_command(), &tune::pi_command(),     &tune::ilc_command(),
                                          &tune::fir_command(), &tune::decode_command(), &tune::ff_command(),
                                          &tune::frf_command()};

int usage(const tune::Command* c, int rc) {
  FILE* to = rc == 0 ? stdout : stderr;
  if (c != nullptr) {
    std::fprintf(to, "%s\n", c->help);
    return rc;
  }
  std::string names;
  for (const tune::Command* k : kCommands) {
    if (!names.empty()) names += '|';
    names += k->name;
  }
  std::fprintf(to,
               "usage: ptp_tune <%s> --in FILE --out HEADER [--report FILE.md] [--machine FILE] [options]\n"
               "  (ptp_tune SUB --help; --machine: the machine description of docs/machine.md)\n",
               names.c_str());
  return rc;
}

// Where tools/plot_tune.py is: next to an installed ptp_tune (<prefix>/bin/../share/ptp), else
// the source tree it was built from.
std::string data_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / PTP_DATA_SUBDIR;
    if (std::filesystem::exists(installed / "tools" / "plot_tune.py", ec)) return installed.string();
  }
  return PTP_SOURCE_DIR;
}

/// Write a whole file and check that every byte arrived (a missing directory, a full disk).
void write_text(const std::string& path, const std::string& text) {
  if (!host::write_text(path, text)) throw tune::Stop{2, path + ": cannot write"};
}

/// The header, then the report and its plot. Every output's directory is checked first: a report
/// that cannot be written leaves no header behind.
void write_all(const tune::Output& o, const std::string& out, const std::string& report_path) {
  for (const std::string& p : {out, report_path}) {
    const std::filesystem::path parent = std::filesystem::path(p).parent_path();
    std::error_code ec;
    if (!p.empty() && !parent.empty() && !std::filesystem::is_directory(parent, ec))
      throw tune::Stop{2, p + ": cannot write (no directory " + parent.string() + "): nothing written"};
  }
  if (o.text.empty()) {
    if (std::string err; !o.header.write(out, err)) throw tune::Stop{2, err};
  } else {  // decode's CSV, frf's table: the text as it is, no header
    write_text(out, o.text);
  }
  std::printf("wrote %s\n", out.c_str());
  if (report_path.empty()) return;
  write_text(report_path, o.report);
  std::printf("wrote %s\n", report_path.c_str());
  if (o.plot.empty()) return;
  write_text(report_path + ".csv", o.plot);
  host::run_plot_script("ptp_tune", data_dir(), "plot_tune.py", report_path + ".csv");
}

/// --machine FILE: its loop rate and current limit, every key checked by name.
tune::Machine read_machine(const std::string& path) {
  tune::Machine m;
  host::ParamSet ms;
  std::string err;
  if (!ms.load_file(path, err) || !host::read_loop_rate(ms, 0.0, m.rate_hz, err))
    throw tune::Stop{2, err.empty() ? path + ": loop.rate_hz is missing" : err};
  m.rate_where = ms.where("loop.rate_hz");
  for (const auto& k : ms.keys())
    if (const std::string why = host::unknown_machine_key(k); !why.empty())
      throw tune::Stop{2, ms.where(k) + ": unknown key " + why};
  for (const char* k : {"plant.current_limit", "plant.x.current_limit", "plant.y.current_limit"}) {
    double v = 0.0;
    if (!ms.has(k)) continue;
    if (!ms.get(k, v, err) || !(v > 0.0))
      throw tune::Stop{2, err.empty() ? ms.where(k) + ": " + k + " must be > 0 A" : err};
    m.current_limit_a = m.current_limit_a > 0.0 ? std::min(m.current_limit_a, v) : v;
  }
  return m;
}

/// One subcommand's run after its options were parsed: stops with a status, or writes and returns 0.
int run(const tune::Command& cmd, tune::Options& opt) {
  // every option a subcommand takes: a mistyped one is an error, never silently ignored
  const auto takes = [&](const std::string& k) {
    return std::find(cmd.options.begin(), cmd.options.end(), k) != cmd.options.end();
  };
  for (const auto& [k, v] : opt.all()) {
    if (k == "in" || k == "out" || k == "report" || k == "machine" || takes(k)) continue;
    std::string list = "--in --out --report --machine";
    for (const auto& m : cmd.options) list += " --" + m;
    throw tune::Stop{2, "unknown option --" + k + " (it takes " + list + ")"};
  }
  // the machine description, when given: defaults and a cross-check of the logs
  tune::Machine machine;
  if (opt.has("machine")) {
    machine = read_machine(opt.str("machine"));
    if (takes("period")) opt.set_default("period", tune::fmt(1.0 / machine.rate_hz));
    if (takes("us") && machine.current_limit_a > 0.0)
      opt.set_default("us", tune::fmt(machine.current_limit_a));
  }
  if (!opt.has("in") || !opt.has("out")) {
    std::fprintf(stderr, "ptp_tune %s: --in and --out are required\n", cmd.name);
    return usage(&cmd, 2);
  }
  const std::string in = opt.str("in"), out = opt.str("out");
  tune::Table t;
  if (std::string err; !cmd.columns.empty() && !tune::read_csv(in, cmd.columns, t, err))
    throw tune::Stop{2, err};
  tune::Output o(std::string(cmd.name) + " from " + std::filesystem::path(in).filename().string());
  o.report = std::string("# ptp_tune ") + cmd.name + "\n\nInput: `" + in + "`" +
             (cmd.columns.empty() ? std::string() : " (" + std::to_string(t.rows()) + " rows)") + ".\n\n";
  tune::Run r{in, opt, machine, t, o};
  cmd.run(r);
  if (const std::string bad = o.header.non_finite(); !bad.empty())  // no header that would not compile
    throw tune::Stop{3, "the result is not finite (" + bad + "): nothing written"};
  write_all(o, out, opt.str("report"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage(nullptr, 2);
  const std::string sub = argv[1];
  const tune::Command* cmd = nullptr;
  for (const tune::Command* k : kCommands)
    if (sub == k->name) cmd = k;
  if (cmd == nullptr) return usage(nullptr, sub == "--help" || sub == "-h" ? 0 : 2);
  std::map<std::string, std::string> values;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") return usage(cmd, 0);
    if (a.rfind("--", 0) != 0 || i + 1 >= argc) {
      std::fprintf(stderr, "ptp_tune %s: '%s' needs a value (options are --name value)\n", sub.c_str(),
                   a.c_str());
      return usage(cmd, 2);
    }
    if (values.count(a.substr(2))) {
      std::fprintf(stderr, "ptp_tune %s: %s given twice\n", sub.c_str(), a.c_str());
      return 2;
    }
    values[a.substr(2)] = argv[++i];
  }
  tune::Options opt(std::move(values));
  try {
    return run(*cmd, opt);
  } catch (const tune::Stop& s) {
    std::fprintf(stderr, "ptp_tune %s: %s\n", sub.c_str(), s.message.c_str());
    return s.status;
  }
}
