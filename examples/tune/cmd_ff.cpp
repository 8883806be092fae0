// SPDX-License-Identifier: MIT
// ptp_tune ff: one or two logged ILC cycles -> our feedforward, FirIncrement + OnePoleTail (+ the
// friction term with --also, + the ripple table with --places), fitted together by least squares.
#include <cmath>
#include <string>
#include <vector>

#include "command.hpp"
#include "tune_lib.hpp"

namespace tune {
namespace {

std::string coefficients(const FfResult& r) { return join(r.c); }

void header(const FfResult& r, int n1, int n2, Header& h) {
  h.line("#include <ptp/paper1/fir_increment.hpp>")
      .line("#include <ptp/paper1/friction_feedforward.hpp>")
      .line("#include <ptp/paper1/one_pole_tail.hpp>\n")
      .line(
          "// our feedforward, fitted together: FirIncrement<T, kFfN1, kFfN2> on the reference's increments,")
      .line(
          "// OnePoleTail at the drive's integral corner and (when fitted: kFfFriction) FrictionFeedforward.")
      .line("// The loop: ptp::PositionLoop<T, ptp::LookaheadQueue<T, kFfN1 + 1, kFfN2>, ptp::PControl<T>,")
      .line("//   ptp::FirIncrement<T, kFfN1, kFfN2>, ptp::OnePoleTail<T>, ptp::FrictionFeedforward<T, 1>,")
      .line(
          "//   ptp::SlidingMode<T>>; the friction block with kFriction (gain 0 when not fitted adds "
          "nothing).");
  h.line("inline constexpr int kFfN1 = " + std::to_string(n1) + ", kFfN2 = " + std::to_string(n2) + ";");
  h.line(std::string("inline constexpr bool kFfFriction = ") + (r.friction ? "true" : "false") + ";");
  h.line("inline constexpr ptp::FirIncrementParams<" + std::to_string(n1 + n2) + "> kFirInc{.c = {" +
         coefficients(r) + "}};");
  h.line("inline constexpr ptp::OnePoleTailParams kTail{.pole = " + fmt(r.tail_pole) +
         ", .gain = " + fmt(r.tail_gain) + "};");
  h.line("inline constexpr ptp::FrictionFeedforwardParams kFriction{.pole = " +
         fmt(r.tail_pole > 0.0 ? r.tail_pole : 1.0) + ", .gain = " + fmt(r.friction_gain) +
         ", .rate_band = " + fmt(r.band) + "};");
  if (!r.ripple) return;
  const std::string ga = join(r.ripple_params.accel_gain), gv = join(r.ripple_params.rate_gain);
  h.line("#include <ptp/paper1/ripple_feedforward.hpp>")
      .line("// the ripple table: ptp::RippleFeedforward<T, " + std::to_string(kRipplePoints) +
            ", 1> in the loop after the tail (its point 0 at position 0)");
  h.line("inline constexpr ptp::RippleFeedforwardParams<" + std::to_string(kRipplePoints) +
         "> kRipple{.pitch_counts = " + fmt(r.ripple_params.pitch_counts) +
         ", .origin_counts = 0, .accel_gain = {" + ga + "}, .rate_gain = {" + gv + "}};");
}

std::string report(const FfResult& r, int n1, int n2, const Options& o, std::size_t places) {
  std::string s =
      "| result | value |\n| --- | --- |\n| window | n1 = " + std::to_string(n1) +
      ", n2 = " + std::to_string(n2) + " |\n| tail | pole " + fmt(r.tail_pole) + ", gain " +
      fmt(r.tail_gain) + " |\n| friction term | " +
      (r.friction ? "gain " + fmt(r.friction_gain) + " (fitted on " + o.str("also") +
                        " too; peak increments " + fmt(r.peak_rate) + " and " + fmt(r.peak_rate_also) + ")"
                  : std::string("none (give --also: a move of another speed)")) +
      " |\n| SSD on the cycle | " + fmt(r.ssd) + " |\n";
  if (r.friction) s += "| SSD on the second move | " + fmt(r.ssd_also) + " |\n";
  if (r.held_out >= 0) s += "| held-out SSD (" + o.str("validate") + ") | " + fmt(r.held_out) + " |\n";
  if (r.ripple)
    s += "| ripple table | " + std::to_string(places + 1) + " places, g_a +- " +
         fmt(r.ripple_accel_amplitude) + ", g_v +- " + fmt(r.ripple_rate_amplitude) +
         " |\n| SSD over the places | " + fmt(r.ssd_places) + " with the table, " +
         fmt(r.ssd_places_without) + " without |\n";
  return s + "\nCoefficients: " + coefficients(r) + "\n";
}

void run(Run& run) {
  const Options& o = run.opt;
  Table at, vt;
  for (const char* k : {"also", "validate"})
    if (std::string err;
        o.has(k) && !read_csv(o.str(k), {"xr", "vhat"}, std::string(k) == "also" ? at : vt, err))
      throw Stop{2, o.str(k) + ": " + err};
  const double corner = o.num("tail-corner", 50.0), period = o.num("period", 0.001);
  if (!(corner >= 0.0) || !(period > 0.0)) throw Stop{2, "--tail-corner must be >= 0 and --period > 0"};
  const int n1 = static_cast<int>(o.whole("n1", 10, 1, 64)), n2 = static_cast<int>(o.whole("n2", 8, 0, 64));
  // --places: a comma-separated list of the other places' cycles
  std::vector<std::string> place_files;
  for (std::string rest = o.str("places"); !rest.empty();) {
    const std::size_t comma = rest.find(',');
    place_files.push_back(rest.substr(0, comma));
    rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
  }
  std::vector<Table> place_tables(place_files.size());
  std::vector<const Table*> places;
  for (std::size_t i = 0; i < place_files.size(); ++i) {
    if (std::string err; !read_csv(place_files[i], {"xr", "vhat"}, place_tables[i], err))
      throw Stop{2, place_files[i] + ": " + err};
    places.push_back(&place_tables[i]);
  }
  if (o.has("places") != o.has("ripple-pitch"))
    throw Stop{2, "--places and --ripple-pitch go together (the ripple table needs both)"};
  const double band = o.num("friction-band", 1.0), ridge = o.num("ridge", 1e-6);
  const auto r = tune_ff(run.table, o.has("also") ? &at : nullptr, o.has("validate") ? &vt : nullptr, n1, n2,
                         corner > 0.0 ? std::exp(-corner * period) : 0.0, band, ridge, places,
                         o.num("ripple-pitch", 0.0));
  if (!r.error.empty()) throw Stop{2, run.in + ": " + r.error};
  for (const double w : r.c)
    if (!(std::fabs(w) <= ptp::max_coefficient)) throw untrusted_value("FirIncrement coefficient", w, w);
  if (!(std::fabs(r.tail_gain) <= ptp::max_coefficient) ||
      !(std::fabs(r.friction_gain) <= ptp::max_coefficient))
    throw untrusted_value("tail or friction gain", r.tail_gain, r.friction_gain);
  if (r.ripple)
    if (const ptp::ErrorInfo e = r.ripple_params.check(); ptp::is_error(e.status))
      throw untrusted("the ripple table", e);
  header(r, n1, n2, run.out.header);
  run.out.report += report(r, n1, n2, o, place_files.size());
}

}  // namespace

const Command& ff_command() {
  static const Command c{
      "ff",
      "ptp_tune ff: one or two logged ILC cycles -> our feedforward: FirIncrement<n1, n2> + OnePoleTail\n"
      "  (+ FrictionFeedforward with --also), fitted together by least squares (docs/tuning.md)\n"
      "  --in FILE     columns xr, vhat (reference and learned signal of one cycle, one row per sample)\n"
      "  --also FILE   the same for a move of another speed: adds the friction term, fitted on both\n"
      "  --n1 N (10)  --n2 N (8)  --tail-corner W (50 rad/s, the drive's kvi; 0: no tail, no friction term)\n"
      "  --period T (0.001 s, or the machine's loop rate)  --friction-band B (1: the reference increment "
      "per\n"
      "                sample from which the sign is full, the log's unit)  --ridge R (1e-6, relative)\n"
      "  --validate FILE   another move's learned cycle: its SSD is reported (held out of the fit)\n"
      "  --places F1,F2,...  the --in move learned at other places over one pitch (xr, vhat; the logs' own\n"
      "                positions): adds RippleFeedforward's table, fitted together with the FIR\n"
      "  --ripple-pitch P  the ripple's period (a linear motor's magnet pitch) in the log's position unit",
      {"also", "n1", "n2", "tail-corner", "period", "friction-band", "ridge", "validate", "places",
       "ripple-pitch"},
      {"xr", "vhat"},
      run};
  return c;
}

}  // namespace tune
