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
//   ptp_tune decode --in stream.bin --out log.csv [--table N]   (ptp/log_frame.hpp frames, e.g. a UART
//   capture)
//
// --machine FILE (every subcommand): the machine description of docs/machine.md. Its loop.rate_hz
// is checked against a log's sample period (nct) and is the default --period (ilc); its
// plant[.x|.y].current_limit is the default --us (pi). A contradiction names both.
// A malformed file gets a message with its line and column, exit status 2, and nothing is written.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "../common/host_io.hpp"
#include "../common/machine.hpp"
#include "log_decode.hpp"
#include "tune_lib.hpp"

namespace {

const char* const kUsage[] = {
    "usage: ptp_tune <nct|pi|ilc|fir|decode|ff> --in FILE --out HEADER [--report FILE.md] [--machine FILE] "
    "[options]\n  (ptp_tune SUB --help; --machine: the machine description of docs/machine.md)",
    "ptp_tune nct: open-loop step record -> NCT table, K, alpha (Sec. 3.2 I), notch and d_micro (IV)\n"
    "  --in FILE     columns t_s, current_A, position_um and velocity_um_s or motor_um: a constant current,\n"
    "                then the drive cut to 0 (the free deceleration is the NCT)\n"
    "  --chord S     slope of the NCT near the origin, 1/s (alpha; default 50)",
    "ptp_tune pi: proportional-gain sweep -> ultimate gain -> PI gains with the eq. 5 check (II-III)\n"
    "  --in FILE     columns kp, current_pp_A (current peak-to-peak once settled, P-only NCTF, one row per "
    "kp)\n"
    "                and optionally run (several sweeps, e.g. per axis and range: the smallest K_Pu counts)\n"
    "  --K K --alpha A   from ptp_tune nct ((um/ms)/A and 1/s);  --us A   current limit u_s (oscillation: pp "
    "> u_s/2)\n"
    "  --zeta Z (2)  --margin M (4): KP = K_Pu / M",
    "ptp_tune ilc: FRF points -> exact convergence region, recommended k, tau and learning band (eqs. 9-12)\n"
    "  --in FILE     columns freq_hz, magnitude, phase_rad of G = position / velocity command (controller "
    "units)\n"
    "  --kp KP       the P gain in the same units;  --period T (0.001 s);  --max-tau N (10 samples)\n"
    "  --move D --move-s T   the move to learn (D in the FRF's position unit, T in s): k, tau and the band\n"
    "                chosen by the predicted error after 10 cycles (ptp::design::choose_ilc, |F| <= 1.0025)\n"
    "  --pre-roll-s T (0.02)  --cycle-s T (pre-roll + move + 0.1 s; IlcParams::cycle_samples, at most 1024)\n"
    "  --move-tol E (1 % of D)  --settle-tol E (0.25 % of D, from 3 ms after the move)\n"
    "  --warm-cycles N (40)  the warm start kIlcWarmStart: what the design learns in N cycles on the FRF's\n"
    "                model (ptp::design::ilc_model_learned, for Ilc::preload); 0: none",
    "ptp_tune fir: one logged ILC cycle -> FIR coefficients (eq. 15), eq. 16, and the SSD-vs-n2 table (Table "
    "2)\n"
    "  --in FILE     columns xr, vhat (reference and learned signal of one cycle, one row per sample)\n"
    "  --n1 N (3)  --n2max N (6)  --n2 N (default: the n2 of least SSD)  --from K --to K (fit window, "
    "samples)\n"
    "  --validate FILE   another move's learned cycle (xr, vhat): n1 in [n1, n1max] and n2 in [0, n2max]\n"
    "                chosen by the SSD on it (held out of the fit);  --n1max N (n1)  --val-from K --val-to K",
    "ptp_tune decode: a captured log stream (ptp/log_frame.hpp frames, e.g. from a UART) -> CSV\n"
    "  --in FILE     the raw bytes;  --out FILE.csv   the header's columns, one row per record\n"
    "  --table N     the table whose frames carry number N (1..255, one per experiment; 1)\n"
    "  damaged frames (a lost or flipped byte) are skipped and counted on stderr",
    "ptp_tune ff: one or two logged ILC cycles -> our feedforward: FirIncrement<n1, n2> + OnePoleTail\n"
    "  (+ FrictionFeedforward with --also), fitted together by least squares (docs/tuning.md)\n"
    "  --in FILE     columns xr, vhat (reference and learned signal of one cycle, one row per sample)\n"
    "  --also FILE   the same for a move of another speed: adds the friction term, fitted on both\n"
    "  --n1 N (10)  --n2 N (8)  --tail-corner W (50 rad/s, the drive's kvi; 0: no tail, no friction term)\n"
    "  --period T (0.001 s, or the machine's loop rate)  --friction-band B (1: the reference increment per\n"
    "                sample from which the sign is full, the log's unit)  --ridge R (1e-6, relative)\n"
    "  --validate FILE   another move's learned cycle: its SSD is reported (held out of the fit)\n"
    "  --places F1,F2,...  the --in move learned at other places over one pitch (xr, vhat; the logs' own\n"
    "                positions): adds RippleFeedforward's table, fitted together with the FIR\n"
    "  --ripple-pitch P  the ripple's period (a linear motor's magnet pitch) in the log's position unit"};

int usage(int which, int rc) {
  std::fprintf(rc == 0 ? stdout : stderr, "%s\n", kUsage[which]);
  return rc;
}

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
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
bool write_text(const std::string& path, const std::string& text, std::string& err) {
  if (host::write_text(path, text)) return true;
  err = path + ": cannot write";
  return false;
}

bool write_all(const tune::Header& h, const std::string& out, const std::string& report_path,
               const std::string& report, const std::string& plot_csv) {
  std::string err;
  // every output's directory first: a report that cannot be written leaves no header behind
  for (const std::string& p : {out, report_path}) {
    const std::filesystem::path parent = std::filesystem::path(p).parent_path();
    std::error_code ec;
    if (!p.empty() && !parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      std::fprintf(stderr, "ptp_tune: %s: cannot write (no directory %s): nothing written\n", p.c_str(),
                   parent.string().c_str());
      return false;
    }
  }
  if (!h.write(out, err)) {
    std::fprintf(stderr, "ptp_tune: %s\n", err.c_str());
    return false;
  }
  std::printf("wrote %s\n", out.c_str());
  if (!report_path.empty()) {
    if (!write_text(report_path, report, err)) {
      std::fprintf(stderr, "ptp_tune: %s\n", err.c_str());
      return false;
    }
    std::printf("wrote %s\n", report_path.c_str());
    if (!plot_csv.empty()) {
      const std::string csv = report_path + ".csv";
      if (!write_text(csv, plot_csv, err)) {
        std::fprintf(stderr, "ptp_tune: %s\n", err.c_str());
        return false;
      }
      host::run_plot_script("ptp_tune", data_dir(), "plot_tune.py", csv);
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage(0, 2);
  const std::string sub = argv[1];
  const int which = sub == "nct"      ? 1
                    : sub == "pi"     ? 2
                    : sub == "ilc"    ? 3
                    : sub == "fir"    ? 4
                    : sub == "decode" ? 5
                    : sub == "ff"     ? 6
                                      : 0;
  if (which == 0) return usage(0, sub == "--help" || sub == "-h" ? 0 : 2);
  std::map<std::string, std::string> opt;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") return usage(which, 0);
    if (a.rfind("--", 0) != 0 || i + 1 >= argc) {
      std::fprintf(stderr, "ptp_tune %s: '%s' needs a value (options are --name value)\n", sub.c_str(),
                   a.c_str());
      return usage(which, 2);
    }
    if (opt.count(a.substr(2))) {
      std::fprintf(stderr, "ptp_tune %s: %s given twice\n", sub.c_str(), a.c_str());
      return 2;
    }
    opt[a.substr(2)] = argv[++i];
  }
  // every option a subcommand takes: a mistyped one is an error, never silently ignored
  const std::vector<std::vector<std::string>> known = {
      {},
      {"chord"},
      {"K", "alpha", "us", "zeta", "margin"},
      {"kp", "period", "max-tau", "move", "move-s", "pre-roll-s", "pre-roll", "cycle-s", "move-tol",
       "settle-tol", "warm-cycles"},
      {"n1", "n2max", "n2", "from", "to", "validate", "n1max", "val-from", "val-to"},
      {"table"},
      {"also", "n1", "n2", "tail-corner", "period", "friction-band", "ridge", "validate", "places",
       "ripple-pitch"}};
  for (const auto& [k, v] : opt) {
    const auto& mine = known[static_cast<std::size_t>(which)];
    if (k == "in" || k == "out" || k == "report" || k == "machine" ||
        std::find(mine.begin(), mine.end(), k) != mine.end())
      continue;
    std::string list = "--in --out --report --machine";
    for (const auto& m : mine) list += " --" + m;
    std::fprintf(stderr, "ptp_tune %s: unknown option --%s (it takes %s)\n", sub.c_str(), k.c_str(),
                 list.c_str());
    return 2;
  }
  const auto num = [&](const char* k, double def, bool required = false) {
    const auto it = opt.find(k);
    if (it == opt.end()) {
      if (required) {
        std::fprintf(stderr, "ptp_tune %s: --%s is required\n", sub.c_str(), k);
        std::exit(2);
      }
      return def;
    }
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (end == it->second.c_str() || *end != '\0' || !std::isfinite(v)) {
      std::fprintf(stderr, "ptp_tune %s: --%s needs a number, got '%s'\n", sub.c_str(), k,
                   it->second.c_str());
      std::exit(2);
    }
    return v;
  };
  // a number within [lo, hi], checked before any conversion (a whole number where `whole`)
  const auto ranged = [&](const char* k, double def, double lo, double hi, bool whole = false,
                          bool required = false) {
    const double v = num(k, def, required);
    if (!opt.count(k)) return v;
    if (!(v >= lo && v <= hi) || (whole && v != std::floor(v))) {
      std::fprintf(stderr, "ptp_tune %s: --%s %s: must be %s in [%g, %g]\n", sub.c_str(), k, opt[k].c_str(),
                   whole ? "a whole number" : "a number", lo, hi);
      std::exit(2);
    }
    return v;
  };
  const auto whole = [&](const char* k, long def, long lo, long hi) {
    return static_cast<long>(
        ranged(k, static_cast<double>(def), static_cast<double>(lo), static_cast<double>(hi), true));
  };
  // the machine description, when given: defaults and a cross-check of the logs
  double machine_hz = 0.0, machine_us = 0.0;
  std::string machine_where;
  if (opt.count("machine")) {
    host::ParamSet ms;
    std::string err;
    if (!ms.load_file(opt["machine"], err) || !host::read_loop_rate(ms, 0.0, machine_hz, err)) {
      if (err.empty()) err = opt["machine"] + ": loop.rate_hz is missing";
      std::fprintf(stderr, "ptp_tune %s: %s\n", sub.c_str(), err.c_str());
      return 2;
    }
    machine_where = ms.where("loop.rate_hz");
    for (const auto& k : ms.keys())
      if (const std::string why = host::unknown_machine_key(k); !why.empty()) {
        std::fprintf(stderr, "ptp_tune %s: %s: unknown key %s\n", sub.c_str(), ms.where(k).c_str(),
                     why.c_str());
        return 2;
      }
    for (const char* k : {"plant.current_limit", "plant.x.current_limit", "plant.y.current_limit"}) {
      double v = 0.0;
      if (!ms.has(k)) continue;
      if (!ms.get(k, v, err) || !(v > 0.0)) {
        std::fprintf(stderr, "ptp_tune %s: %s\n", sub.c_str(),
                     err.empty() ? (ms.where(k) + ": " + k + " must be > 0 A").c_str() : err.c_str());
        return 2;
      }
      machine_us = machine_us > 0.0 ? std::min(machine_us, v) : v;
    }
    if ((which == 3 || which == 6) && !opt.count("period")) opt["period"] = fmt(1.0 / machine_hz);
    if (which == 2 && !opt.count("us") && machine_us > 0.0) opt["us"] = fmt(machine_us);
  }
  if (!opt.count("in") || !opt.count("out")) {
    std::fprintf(stderr, "ptp_tune %s: --in and --out are required\n", sub.c_str());
    return usage(which, 2);
  }
  const std::string in = opt["in"], out = opt["out"], rep = opt.count("report") ? opt["report"] : "";
  if (which == 5) {  // decode: bytes -> CSV
    std::ifstream f(in, std::ios::binary);
    if (!f) {
      std::fprintf(stderr, "ptp_tune decode: cannot read %s\n", in.c_str());
      return 2;
    }
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), {});
    const tune::DecodedLog log = tune::decode_log(bytes);
    std::size_t rows = 0;
    for (const auto& tab : log.tables) rows += tab.header_lost() ? 0u : tab.rows.size();
    std::fprintf(stderr, "ptp_tune decode: %zu frames, %zu damaged, %zu missing, %zu rows", log.frames_ok,
                 log.frames_bad, log.frames_missing, rows);
    if (log.rows_refused() > 0)
      std::fprintf(stderr, " (%zu refused: not their table's width, or their table's header lost)",
                   log.rows_refused());
    if (log.frames_unknown > 0) std::fprintf(stderr, " (%zu frames of no table)", log.frames_unknown);
    std::fprintf(stderr, "\n");
    for (const auto& tab : log.tables) {
      if (tab.header_lost()) {
        std::fprintf(stderr, "  table %u: header lost (%zu rows, their columns unknown)\n", tab.id,
                     tab.rows.size());
        continue;
      }
      std::string cols;
      for (const auto& c : tab.columns) cols += (cols.empty() ? "" : ",") + c;
      std::fprintf(stderr, "  table %u: %s (%zu rows)", tab.id, cols.c_str(), tab.rows.size());
      if (tab.rows_wrong_width > 0)
        std::fprintf(stderr, " (%zu of another width refused)", tab.rows_wrong_width);
      if (tab.headers_conflicting > 0)
        std::fprintf(stderr, " (%zu header frames naming other columns ignored)", tab.headers_conflicting);
      std::fprintf(stderr, "\n");
    }
    if (log.tables.empty()) {
      std::fprintf(stderr, "ptp_tune decode: %s: no frame of any table\n", in.c_str());
      return 2;
    }
    // a table is the number its frames carry, never its place in the stream
    const double which_table = ranged("table", 1.0, 1.0, 255.0, true);
    const auto id = static_cast<unsigned>(which_table);
    const tune::LogTable* found = log.find(id);
    if (found == nullptr) {
      std::string ids;
      for (const auto& tab : log.tables) ids += (ids.empty() ? "" : ", ") + std::to_string(tab.id);
      std::fprintf(stderr, "ptp_tune decode: --table %u: no such table in the stream (it holds %s)\n", id,
                   ids.c_str());
      return 2;
    }
    const tune::LogTable& tab = *found;
    if (tab.header_lost()) {
      std::fprintf(stderr,
                   "ptp_tune decode: table %u: its header frame was lost, so its %zu rows have no column "
                   "names: not written (capture again, or send the header more than once)\n",
                   id, tab.rows.size());
      return 2;
    }
    for (std::size_t c = 0; c < tab.columns.size(); ++c)
      for (std::size_t d = 0; d < c; ++d)
        if (tab.columns[c] == tab.columns[d]) {
          std::fprintf(stderr, "ptp_tune decode: table %u names column '%s' twice: not written\n", id,
                       tab.columns[c].c_str());
          return 2;
        }
    for (std::size_t r = 0; r < tab.rows.size(); ++r)
      for (std::size_t c = 0; c < tab.rows[r].size(); ++c)
        if (!std::isfinite(tab.rows[r][c])) {
          std::fprintf(stderr, "ptp_tune decode: table %u, row %zu, column '%s' is %g: not written\n", id,
                       r + 1, c < tab.columns.size() ? tab.columns[c].c_str() : "?", tab.rows[r][c]);
          return 2;
        }
    std::string csv;
    for (std::size_t c = 0; c < tab.columns.size(); ++c) csv += (c ? "," : "") + tab.columns[c];
    csv += "\n";
    for (const auto& row : tab.rows) {
      for (std::size_t c = 0; c < row.size(); ++c) csv += (c ? "," : "") + fmt(row[c]);
      csv += "\n";
    }
    std::string werr;
    if (!write_text(out, csv, werr)) {
      std::fprintf(stderr, "ptp_tune decode: %s\n", werr.c_str());
      return 2;
    }
    std::printf("wrote %s\n", out.c_str());
    return 0;
  }
  const std::vector<std::vector<std::string>> required = {{},
                                                          {"t_s", "current_A", "position_um"},
                                                          {"kp", "current_pp_A"},
                                                          {"freq_hz", "magnitude", "phase_rad"},
                                                          {"xr", "vhat"},
                                                          {},
                                                          {"xr", "vhat"}};
  tune::Table t;
  std::string err;
  if (!tune::read_csv(in, required[static_cast<std::size_t>(which)], t, err)) {
    std::fprintf(stderr, "ptp_tune %s: %s\n", sub.c_str(), err.c_str());
    return 2;
  }
  // a result the block would refuse, or not a number: nothing is written, exit 3
  const auto untrusted = [&](const char* what, const ptp::ErrorInfo& e) {
    std::fprintf(stderr, "ptp_tune %s: %s: %s.%s%s is %s: nothing written\n", sub.c_str(), what, e.where,
                 e.field, e.index >= 0 ? ("[" + std::to_string(e.index) + "]").c_str() : "",
                 ptp::to_string(e.status));
    return 3;
  };
  const auto untrusted_value = [&](const char* what, double a, double b) {
    std::fprintf(stderr, "ptp_tune %s: %s %g, %g: beyond what a block accepts (|v| <= %g): nothing written\n",
                 sub.c_str(), what, a, b, ptp::max_coefficient);
    return 3;
  };
  tune::Header h(sub + " from " + std::filesystem::path(in).filename().string());
  std::string report = "# ptp_tune " + sub + "\n\nInput: `" + in + "` (" + std::to_string(t.rows()) +
                       " rows).\n\n",
              plot;

  if (which == 1) {
    const auto r = tune::tune_nct(t, ranged("chord", 50.0, 1e-3, 1e6));
    if (!r.error.empty()) {
      std::fprintf(stderr, "ptp_tune nct: %s: %s\n", in.c_str(), r.error.c_str());
      return 2;
    }
    // the stated units (t_s in s, positions in um): a log in ms or mm gives K 1000x off, so a
    // sample period or a top speed no control loop has is refused, naming the unit to check
    if (!(r.period_ms >= 1e-3 && r.period_ms <= 10.0)) {
      std::fprintf(
          stderr,
          "ptp_tune nct: %s: a sample period of %g ms (t_s) is not a control loop's (1 us .. 10 ms): "
          "is t_s in seconds?\n",
          in.c_str(), r.period_ms);
      return 2;
    }
    if (!(r.top_speed >= 0.5 && r.top_speed <= 1e4)) {
      std::fprintf(stderr,
                   "ptp_tune nct: %s: the free deceleration starts at %g mm/s (0.5 .. 10000 expected): is "
                   "position_um in um?\n",
                   in.c_str(), r.top_speed);
      return 2;
    }
    if (const ptp::ErrorInfo e = r.nct.check(); ptp::is_error(e.status)) return untrusted("the NCT table", e);
    if (machine_hz > 0.0 && std::fabs(r.period_ms * 1e-3 * machine_hz - 1.0) > 0.01) {
      std::fprintf(
          stderr,
          "ptp_tune nct: the log's sample period %g ms (t_s of %s) contradicts loop.rate_hz = %g (%s)\n",
          r.period_ms, in.c_str(), machine_hz, machine_where.c_str());
      return 2;
    }
    // step IV failed: the NCT is still good; no notch comes out, and that is said, not implied
    if (!r.mode_error.empty())
      std::fprintf(stderr,
                   "ptp_tune nct: warning: %s: %s; kNotchHz = 0 (no notch): if the machine has a nut mode, "
                   "give the notch by hand (paper 2 takes step IV from the X axis's step)\n",
                   in.c_str(), r.mode_error.c_str());
    h.line("#include <ptp/nct_table.hpp>\n")
        .line("// Controller units: um, ms, A (docs/paper2.md). Configure at run time with set_params(kNct),")
        .line("// or at compile time (no design math in the image, ptp/compile_time.hpp):")
        .line("//   constinit auto g_nct = ptp::make_configured<ptp::NctTable<T, " +
              std::to_string(tune::kNctPoints) + ">>(kNct);");
    std::string rates;
    for (std::size_t i = 0; i < tune::kNctPoints; ++i) rates += (i ? ", " : "") + fmt(r.nct.rate[i]);
    h.line("inline constexpr ptp::NctTableParams<" + std::to_string(tune::kNctPoints) + "> kNct{.spacing = " +
           fmt(r.nct.spacing) + ", .rate = {" + rates + "}, .alpha = " + fmt(r.nct.alpha) + "};");
    h.num("kNctK", r.K, "eq. 1 K, (um/ms)/A")
        .num("kNctAlphaFit", r.alpha_fit, "eq. 1 alpha of the step, 1/ms");
    h.num("kNotchHz", r.notch_hz,
          r.mode_error.empty() ? "step IV: the nut mode (0: none in the step's deflection)"
                               : "step IV FAILED (see the report): no notch")
        .num("kDMicroUm", r.d_micro_um, "micro-dynamic range, um");
    report += "| result | value |\n| --- | --- |\n| sample period | " + fmt(r.period_ms) +
              " ms |\n| NCT top speed | " + fmt(r.top_speed) + " mm/s |\n| grid | " + fmt(r.nct.spacing) +
              " um x " + std::to_string(tune::kNctPoints) + " |\n| alpha (chord) | " +
              fmt(r.nct.alpha * 1e3) + " 1/s |\n| K (eq. 1) | " + fmt(r.K) +
              " (mm/s)/A |\n| alpha of the step | " + fmt(r.alpha_fit * 1e3) + " 1/s |\n| notch | " +
              fmt(r.notch_hz) + " Hz |\n| d_micro | " + fmt(r.d_micro_um) + " um |\n| step IV | " +
              ptp::to_string(r.mode.status) + ", confidence " + fmt(r.mode.confidence) + " (" +
              r.mode_method + "; crossings " + fmt(r.mode.crossings_hz) + " Hz, spectrum " +
              fmt(r.mode.spectral_hz) + " Hz) |\n";
    if (!r.mode_error.empty()) report += "\n**Warning.** " + r.mode_error + "; no notch.\n";
    plot = "distance_um,nct_speed_mm_s\n";
    for (std::size_t i = 0; i < tune::kNctPoints; ++i)
      plot += fmt(r.nct.spacing * static_cast<double>(i)) + "," + fmt(r.nct.rate[i]) + "\n";
  } else if (which == 2) {
    const auto r = tune::tune_pi(t, ranged("K", 0, 1e-9, 1e9, false, true),
                                 ranged("alpha", 0, 1e-6, 1e6, false, true), ranged("zeta", 2.0, 1e-3, 100.0),
                                 ranged("margin", 4.0, 1.0, 1e3), ranged("us", 0, 1e-6, 1e6, false, true));
    if (!r.error.empty()) {
      std::fprintf(stderr, "ptp_tune pi: %s: %s\n", in.c_str(), r.error.c_str());
      return 2;
    }
    if (!(r.gains.kp > 0.0 && r.gains.kp <= ptp::max_coefficient) ||
        !(r.gains.ki >= 0.0 && r.gains.ki <= ptp::max_coefficient))
      return untrusted_value("PI gains kp, ki", r.gains.kp, r.gains.ki);
    h.line("// PI gains (eq. 3), controller units um, ms, A; eq. 5 holds.");
    h.num("kPiKp", r.gains.kp)
        .num("kPiKi", r.gains.ki)
        .num("kPiKpu", r.kpu, "ultimate proportional gain")
        .num("kPiZeta", r.gains.zeta)
        .num("kPiWn", r.gains.wn, "1/ms");
    if (r.runs.size() > 1) {
      report += "| run | gains tried | K_Pu |\n| --- | --- | --- |\n";
      for (const auto& run : r.runs)
        report += "| " + fmt(run.run) + " | " + std::to_string(run.gains) + " | " + fmt(run.kpu) + " |\n";
      report += "\nThe smallest K_Pu counts (one parameter set for every run).\n\n";
    }
    report += "| result | value |\n| --- | --- |\n| K_Pu | " + fmt(r.kpu) + " |\n| KP | " + fmt(r.gains.kp) +
              " |\n| KI | " + fmt(r.gains.ki) + " |\n| zeta, wn | " + fmt(r.gains.zeta) + ", " +
              fmt(r.gains.wn) + " 1/ms |\n| eq. 5 | holds (KP < K_Pu) |\n";
    plot = "kp,current_pp_A\n";
    for (std::size_t i = 0; i < t.rows(); ++i)
      plot += fmt(t.col("kp")[i]) + "," + fmt(t.col("current_pp_A")[i]) + "\n";
  } else if (which == 3) {
    tune::IlcMove mv;
    const bool with_move = opt.count("move") > 0;
    if (with_move) {
      mv.distance = num("move", 0);
      mv.duration_s = num("move-s", 0, true);
      if (opt.count("pre-roll")) {  // before 0.2 a sample count; a time now, never silently ignored
        std::fprintf(stderr, "ptp_tune ilc: --pre-roll N (samples) is now --pre-roll-s T (seconds)\n");
        return 2;
      }
      mv.pre_roll_s = num("pre-roll-s", 0.020);
      mv.cycle_s = num("cycle-s", 0);
      mv.move_tolerance = num("move-tol", 0);
      mv.settle_tolerance = num("settle-tol", 0);
      mv.warm_cycles = static_cast<unsigned>(whole("warm-cycles", 40, 0, 1000));
    }
    const double period = ranged("period", 1e-3, 1e-6, 1.0);
    // the FRF must be one the design can use: positive magnitudes, frequencies below Nyquist,
    // enough points over the band (the design's band is checked against its end below)
    const auto& fq = t.col("freq_hz");
    const auto& mag = t.col("magnitude");
    double f_lo = 0.0, f_hi = 0.0;
    for (std::size_t i = 0; i < t.rows(); ++i) {
      if (!(fq[i] > 0.0) || !(fq[i] < 0.5 / period) || !(mag[i] > 0.0)) {
        std::fprintf(stderr,
                     "ptp_tune ilc: %s, row %zu: freq_hz %g, magnitude %g: a point needs 0 < freq_hz < "
                     "%g (Nyquist at --period %g s) and magnitude > 0\n",
                     in.c_str(), i + 1, fq[i], mag[i], 0.5 / period, period);
        return 2;
      }
      f_lo = i == 0 ? fq[i] : std::min(f_lo, fq[i]);
      f_hi = std::max(f_hi, fq[i]);
    }
    if (t.rows() < 8 || f_hi < 10.0 * f_lo) {
      std::fprintf(stderr,
                   "ptp_tune ilc: %s: %zu FRF points over %g-%g Hz: the design needs at least 8 points over "
                   "a decade or more (measure from well below the loop's bandwidth to near Nyquist)\n",
                   in.c_str(), t.rows(), f_lo, f_hi);
      return 2;
    }
    const auto r = tune::tune_ilc(t, ranged("kp", 0, 1e-12, 1e12, false, true), period,
                                  static_cast<int>(whole("max-tau", 10, 0, 1000)), with_move ? &mv : nullptr);
    if (!r.error.empty()) {
      std::fprintf(stderr, "ptp_tune ilc: %s: %s\n", in.c_str(), r.error.c_str());
      return 2;
    }
    if (const double band = r.has_choice ? r.choice.cutoff_hz : r.best.band9;
        std::isfinite(band) && band > f_hi) {
      std::fprintf(stderr,
                   "ptp_tune ilc: %s: the design's learning band reaches %g Hz, beyond the FRF's last point "
                   "at %g Hz: measure the FRF up to the band\n",
                   in.c_str(), band, f_hi);
      return 2;
    }
    if (r.has_choice && r.choice.status == ptp::Status::warn_targets_missed) {  // its own verdict
      std::fprintf(stderr,
                   "ptp_tune ilc: %s: the best design (k %g, tau %zu, band %g Hz) is predicted to miss the "
                   "targets after 10 cycles: %g during the move (--move-tol %g), %g after it (--settle-tol "
                   "%g): nothing written. Raise --kp (the P loop's bandwidth), lengthen the move, or "
                   "relax the tolerances\n",
                   in.c_str(), r.choice.k, r.choice.tau_samples, r.choice.cutoff_hz, r.choice.move_max,
                   mv.move_tolerance > 0 ? mv.move_tolerance : 0.01 * std::fabs(mv.distance),
                   r.choice.settle_max,
                   mv.settle_tolerance > 0 ? mv.settle_tolerance : 0.0025 * std::fabs(mv.distance));
      return 3;
    }
    if (r.has_choice) {
      const auto& c = r.choice;
      h.line(
          "// ILC chosen for the move (ptp::design::choose_ilc on the logged FRF): the smallest predicted "
          "error "
          "after\n// 10 cycles among the designs whose exact factor |1 - Q(1 - G^)| stays <= 1.0025 at every "
          "point.");
      h.num("kIlcK", c.k)
          .num("kIlcTauSamples", static_cast<double>(c.tau_samples))
          .num("kIlcBandHz", c.cutoff_hz, "the zero-phase band's cut-off (IlcParams::cutoff_hz)")
          .line("inline constexpr unsigned kIlcSections = " + std::to_string(c.sections) +
                ";  // the band's sections: ptp::Ilc<T, N, kIlcSections>")
          .line("inline constexpr unsigned kIlcCycleSamples = " + std::to_string(r.cycle_samples) +
                ";  // IlcParams::cycle_samples, with N >= it");
      report += "Chosen for the move (" + fmt(mv.distance) + " in " + fmt(mv.duration_s) + " s, cycle of " +
                std::to_string(r.cycle_samples) + " samples): k = " + fmt(c.k) + " (k/Kp " + fmt(c.k_ratio) +
                "), tau = " + std::to_string(c.tau_samples) + " samples, band " + fmt(c.cutoff_hz) +
                " Hz with " + std::to_string(c.sections) + " section(s); worst |F| " + fmt(c.worst_factor) +
                " at " + fmt(c.worst_factor_hz) + " Hz; predicted max error: P only " + fmt(c.p_only_max) +
                ", after 10 cycles " + fmt(c.move_max) + " during the move and " + fmt(c.settle_max) +
                " from 3 ms after it (" + std::to_string(c.candidates) +
                " designs within the bound). The prediction is linear: check " +
                "the cycles on the machine.\n\n";
      if (!r.warm.empty()) {
        std::string w;
        for (std::size_t i = 0; i < r.warm.size(); ++i) w += (i ? ", " : "") + fmt(r.warm[i]);
        h.line("// the warm start: what this design learns in " + std::to_string(mv.warm_cycles) +
               " cycles on the logged FRF's linear model")
            .line("// (ptp::design::ilc_model_learned); ilc.preload(kIlcWarmStart) before the first cycle")
            .line("inline constexpr double kIlcWarmStart[" + std::to_string(r.warm.size()) + "] = {" + w +
                  "};");
        report += "Warm start: what the design learns in " + std::to_string(mv.warm_cycles) +
                  " cycles on the FRF's model is in kIlcWarmStart (Ilc::preload); the machine then learns "
                  "what the model misses.\n\n";
      }
    } else {
      h.line(
          "// ILC (eqs. 9-12 on the logged FRF): k from eq. 11 at the lowest frequency, tau with the widest "
          "exact band.");
      h.num("kIlcK", r.best.k)
          .num("kIlcTauSamples", r.best.tau)
          .num("kIlcBandHz", r.best.band9, "eq. 9 holds below this");
    }
    report += "Kp|G| = 1 at " + fmt(r.unity_hz) +
              " Hz: eq. 10 is valid only well below it.\n\n| tau | k (eq. 11) | eq. 9 band Hz | eq. 10 band "
              "Hz | |G^| at the lowest f |\n| --- | --- | --- | --- | --- |\n";
    plot = "tau,band9_hz,band10_hz\n";
    for (const auto& row : r.rows) {
      report += "| " + std::to_string(row.tau) + " | " + fmt(row.k) + " | " + fmt(row.band9) + " | " +
                fmt(row.band10) + " | " + fmt(row.factor_low) + " |\n";
      plot += std::to_string(row.tau) + "," + fmt(std::isfinite(row.band9) ? row.band9 : -1) + "," +
              fmt(std::isfinite(row.band10) ? row.band10 : -1) + "\n";
    }
    report += "\nRecommended: tau = " + std::to_string(r.best.tau) + " samples, k = " + fmt(r.best.k) +
              ", a zero-phase band at or below " + fmt(r.best.band9) +
              " Hz (check |1 - Q(1 - G^)| <= 1 with ptp::design::worst_factor).\n";
  } else if (which == 6) {
    tune::Table at, vt;
    for (const char* k : {"also", "validate"})
      if (opt.count(k) && !tune::read_csv(opt[k], {"xr", "vhat"}, std::string(k) == "also" ? at : vt, err)) {
        std::fprintf(stderr, "ptp_tune ff: %s: %s\n", opt[k].c_str(), err.c_str());
        return 2;
      }
    const double corner = num("tail-corner", 50.0), period = num("period", 0.001);
    if (!(corner >= 0.0) || !(period > 0.0)) {
      std::fprintf(stderr, "ptp_tune ff: --tail-corner must be >= 0 and --period > 0\n");
      return 2;
    }
    const int n1 = static_cast<int>(whole("n1", 10, 1, 64)), n2 = static_cast<int>(whole("n2", 8, 0, 64));
    // --places: a comma-separated list of the other places' cycles
    std::vector<std::string> place_files;
    for (std::string rest = opt.count("places") ? opt["places"] : ""; !rest.empty();) {
      const std::size_t comma = rest.find(',');
      place_files.push_back(rest.substr(0, comma));
      rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
    }
    std::vector<tune::Table> place_tables(place_files.size());
    std::vector<const tune::Table*> places;
    for (std::size_t i = 0; i < place_files.size(); ++i) {
      if (!tune::read_csv(place_files[i], {"xr", "vhat"}, place_tables[i], err)) {
        std::fprintf(stderr, "ptp_tune ff: %s: %s\n", place_files[i].c_str(), err.c_str());
        return 2;
      }
      places.push_back(&place_tables[i]);
    }
    if (opt.count("places") != opt.count("ripple-pitch")) {
      std::fprintf(stderr,
                   "ptp_tune ff: --places and --ripple-pitch go together (the ripple table needs both)\n");
      return 2;
    }
    const auto r =
        tune::tune_ff(t, opt.count("also") ? &at : nullptr, opt.count("validate") ? &vt : nullptr, n1, n2,
                      corner > 0.0 ? std::exp(-corner * period) : 0.0, num("friction-band", 1.0),
                      num("ridge", 1e-6), places, num("ripple-pitch", 0.0));
    if (!r.error.empty()) {
      std::fprintf(stderr, "ptp_tune ff: %s: %s\n", in.c_str(), r.error.c_str());
      return 2;
    }
    for (const double w : r.c)
      if (!(std::fabs(w) <= ptp::max_coefficient)) return untrusted_value("FirIncrement coefficient", w, w);
    if (!(std::fabs(r.tail_gain) <= ptp::max_coefficient) ||
        !(std::fabs(r.friction_gain) <= ptp::max_coefficient))
      return untrusted_value("tail or friction gain", r.tail_gain, r.friction_gain);
    if (r.ripple)
      if (const ptp::ErrorInfo e = r.ripple_params.check(); ptp::is_error(e.status))
        return untrusted("the ripple table", e);
    const std::string taps = std::to_string(n1 + n2);
    std::string c;
    for (std::size_t i = 0; i < r.c.size(); ++i) c += (i ? ", " : "") + fmt(r.c[i]);
    h.line("#include <ptp/fir_increment.hpp>")
        .line("#include <ptp/friction_feedforward.hpp>")
        .line("#include <ptp/one_pole_tail.hpp>\n")
        .line(
            "// our feedforward, fitted together: FirIncrement<T, kFfN1, kFfN2> on the reference's "
            "increments,")
        .line(
            "// OnePoleTail at the drive's integral corner and (when fitted: kFfFriction) "
            "FrictionFeedforward.")
        .line("// The loop: ptp::PositionLoop<T, ptp::LookaheadQueue<T, kFfN1 + 1, kFfN2>, ptp::PControl<T>,")
        .line("//   ptp::FirIncrement<T, kFfN1, kFfN2>, ptp::OnePoleTail<T>, ptp::FrictionFeedforward<T, 1>,")
        .line(
            "//   ptp::SlidingMode<T>>; the friction block with kFriction (gain 0 when not fitted adds "
            "nothing).");
    h.line("inline constexpr int kFfN1 = " + std::to_string(n1) + ", kFfN2 = " + std::to_string(n2) + ";");
    h.line(std::string("inline constexpr bool kFfFriction = ") + (r.friction ? "true" : "false") + ";");
    h.line("inline constexpr ptp::FirIncrementParams<" + taps + "> kFirInc{.c = {" + c + "}};");
    h.line("inline constexpr ptp::OnePoleTailParams kTail{.pole = " + fmt(r.tail_pole) +
           ", .gain = " + fmt(r.tail_gain) + "};");
    h.line("inline constexpr ptp::FrictionFeedforwardParams kFriction{.pole = " +
           fmt(r.tail_pole > 0.0 ? r.tail_pole : 1.0) + ", .gain = " + fmt(r.friction_gain) +
           ", .rate_band = " + fmt(r.band) + "};");
    if (r.ripple) {
      std::string ga, gv;
      for (std::size_t i = 0; i < tune::kRipplePoints; ++i) {
        ga += (i ? ", " : "") + fmt(r.ripple_params.accel_gain[i]);
        gv += (i ? ", " : "") + fmt(r.ripple_params.rate_gain[i]);
      }
      h.line("#include <ptp/ripple_feedforward.hpp>")
          .line("// the ripple table: ptp::RippleFeedforward<T, " + std::to_string(tune::kRipplePoints) +
                ", 1> in the loop after the tail (its point 0 at position 0)");
      h.line("inline constexpr ptp::RippleFeedforwardParams<" + std::to_string(tune::kRipplePoints) +
             "> kRipple{.pitch_counts = " + fmt(r.ripple_params.pitch_counts) +
             ", .origin_counts = 0, .accel_gain = {" + ga + "}, .rate_gain = {" + gv + "}};");
    }
    report +=
        "| result | value |\n| --- | --- |\n| window | n1 = " + std::to_string(n1) +
        ", n2 = " + std::to_string(n2) + " |\n| tail | pole " + fmt(r.tail_pole) + ", gain " +
        fmt(r.tail_gain) + " |\n| friction term | " +
        (r.friction ? "gain " + fmt(r.friction_gain) + " (fitted on " + opt["also"] +
                          " too; peak increments " + fmt(r.peak_rate) + " and " + fmt(r.peak_rate_also) + ")"
                    : std::string("none (give --also: a move of another speed)")) +
        " |\n| SSD on the cycle | " + fmt(r.ssd) + " |\n";
    if (r.friction) report += "| SSD on the second move | " + fmt(r.ssd_also) + " |\n";
    if (r.held_out >= 0) report += "| held-out SSD (" + opt["validate"] + ") | " + fmt(r.held_out) + " |\n";
    if (r.ripple)
      report += "| ripple table | " + std::to_string(place_files.size() + 1) + " places, g_a +- " +
                fmt(r.ripple_accel_amplitude) + ", g_v +- " + fmt(r.ripple_rate_amplitude) +
                " |\n| SSD over the places | " + fmt(r.ssd_places) + " with the table, " +
                fmt(r.ssd_places_without) + " without |\n";
    report += "\nCoefficients: " + c + "\n";
  } else {
    tune::Table vt;
    const bool validate = opt.count("validate") > 0;
    if (validate && !tune::read_csv(opt["validate"], {"xr", "vhat"}, vt, err)) {
      std::fprintf(stderr, "ptp_tune fir: %s: %s\n", opt["validate"].c_str(), err.c_str());
      return 2;
    }
    const auto r = tune::tune_fir(
        t, static_cast<int>(whole("n1", 3, 1, 64)), static_cast<int>(whole("n2max", 6, 0, 64)),
        static_cast<int>(whole("n2", -1, -1, 64)), whole("from", 0, 0, 100000000),
        whole("to", -1, -1, 100000000), validate ? &vt : nullptr, whole("val-from", 0, 0, 100000000),
        whole("val-to", -1, -1, 100000000), static_cast<int>(whole("n1max", 0, 0, 64)));
    if (!r.error.empty()) {
      std::fprintf(stderr, "ptp_tune fir: %s: %s\n", in.c_str(), r.error.c_str());
      return 2;
    }
    for (const double w : r.w)
      if (!(std::fabs(w) <= ptp::max_coefficient)) return untrusted_value("FIR weight", w, w);
    const int n1 = r.n1;
    h.line("#include <ptp/fir.hpp>\n")
        .line("// eq. 13 coefficients w_1..w_{n1+n2} after eq. 16 (sum = 0): ptp::FirParams<" +
              std::to_string(n1 + static_cast<int>(r.n2)) + ">{.w = kFirW...}");
    std::string w;
    for (std::size_t i = 0; i < r.w.size(); ++i) w += (i ? ", " : "") + fmt(r.w[i]);
    h.line("inline constexpr int kFirN1 = " + std::to_string(n1) + ", kFirN2 = " + std::to_string(r.n2) +
           ";");
    h.line("inline constexpr double kFirW[] = {" + w + "};");
    h.line("// the block's parameters: set_params(kFir), or at compile time (ptp/compile_time.hpp)")
        .line("//   constinit auto g_fir = ptp::make_configured<ptp::Fir<T, kFirN1, kFirN2>>(kFir);");
    // in Q15: representable, and the narrow register's bound (the test set_params makes)
    double l1 = 0.0;
    std::uint64_t raw_l1 = 0;
    bool q15 = true;
    for (const double wi : r.w) {
      l1 += std::fabs(wi);
      q15 = q15 && ptp::representable<ptp::q15>(wi);
      const auto raw = ptp::from_double<ptp::q15>(wi).raw();
      raw_l1 += static_cast<std::uint64_t>(raw < 0 ? -raw : raw);
    }
    h.line(
        "// sum |w| = " + fmt(l1) +
        (!q15 ? ": a weight Q15 cannot hold (beyond +-1, or rounding to 0), so a Q15 Fir refuses them"
                " (out_of_range); use Q15.16 or float"
         : ptp::narrow_fits<ptp::q15>(raw_l1)
             ? ": in Q15 ptp::Fir<q15, kFirN1, kFirN2, ptp::FirSum::narrow> takes these weights (sum |w| < 2:"
               " no test per step; docs/fixed_point.md)"
             : ": in Q15 keep the default FirSum::by_weights (sum |w| >= 2: the wide sum)"));
    h.line("inline constexpr ptp::FirParams<" + std::to_string(n1 + static_cast<int>(r.n2)) +
           "> kFir{.w = {" + w + "}};");
    if (r.validated) {
      report += "| n1 | n2 | SSD on the fitted cycle (eq. 15) | held-out SSD (eq. 16, " + opt["validate"] +
                ") |\n| --- | --- | --- | --- |\n";
      plot = "n1,n2,ssd,held_out\n";
      for (const auto& row : r.rows) {
        report += "| " + std::to_string(row.n1) + " | " + std::to_string(row.n2) + " | " + fmt(row.ssd) +
                  " | " + fmt(row.held_out) + " |\n";
        plot += std::to_string(row.n1) + "," + std::to_string(row.n2) + "," + fmt(row.ssd) + "," +
                fmt(row.held_out) + "\n";
      }
      report += "\nChosen by the held-out SSD: n1 = " + std::to_string(r.n1) +
                ", n2 = " + std::to_string(r.n2) + "; coefficients after eq. 16: " + w + "\n";
    } else {
      report += "| n2 | SSD (eq. 15) |\n| --- | --- |\n";
      plot = "n2,ssd\n";
      for (const auto& [n2, s] : r.ssd) {
        report += "| " + std::to_string(n2) + " | " + fmt(s) + " |\n";
        plot += std::to_string(n2) + "," + fmt(s) + "\n";
      }
      report += "\nChosen n2 = " + std::to_string(r.n2) + "; coefficients after eq. 16: " + w + "\n";
    }
  }
  if (const std::string bad = h.non_finite(); !bad.empty()) {  // no header that would not compile
    std::fprintf(stderr, "ptp_tune %s: the result is not finite (%s): nothing written\n", sub.c_str(),
                 bad.c_str());
    return 3;
  }
  return write_all(h, out, rep, report, plot) ? 0 : 2;
}
