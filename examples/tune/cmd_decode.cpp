// SPDX-License-Identifier: MIT
// ptp_tune decode: a captured log stream (ptp/runtime/log_frame.hpp frames, e.g. a UART capture) -> one
// table of it as CSV. A table is the number its frames carry, never its place in the stream.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "command.hpp"
#include "log_decode.hpp"

namespace tune {
namespace {

/// What the stream held, on stderr: frames, damage, and each table with its columns.
void summary(const DecodedLog& log) {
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
}

/// The table as CSV, after the checks that keep a CSV no tool would trust from being written.
std::string csv(const LogTable& tab) {
  const unsigned id = tab.id;
  if (tab.header_lost())
    throw Stop{2, "table " + std::to_string(id) + ": its header frame was lost, so its " +
                      std::to_string(tab.rows.size()) +
                      " rows have no column names: not written (capture again, or send the header more than "
                      "once)"};
  for (std::size_t c = 0; c < tab.columns.size(); ++c)
    for (std::size_t d = 0; d < c; ++d)
      if (tab.columns[c] == tab.columns[d])
        throw Stop{
            2, "table " + std::to_string(id) + " names column '" + tab.columns[c] + "' twice: not written"};
  for (std::size_t r = 0; r < tab.rows.size(); ++r)
    for (std::size_t c = 0; c < tab.rows[r].size(); ++c)
      if (!std::isfinite(tab.rows[r][c]))
        throw Stop{2, "table " + std::to_string(id) + ", row " + std::to_string(r + 1) + ", column '" +
                          (c < tab.columns.size() ? tab.columns[c] : std::string("?")) + "' is " +
                          fmt_g(tab.rows[r][c]) + ": not written"};
  std::string s = join(tab.columns, ",") + "\n";
  for (const auto& row : tab.rows) s += join(row, ",") + "\n";
  return s;
}

void run(Run& run) {
  std::ifstream f(run.in, std::ios::binary);
  if (!f) throw Stop{2, "cannot read " + run.in};
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), {});
  const DecodedLog log = decode_log(bytes);
  summary(log);
  if (log.tables.empty()) throw Stop{2, run.in + ": no frame of any table"};
  const auto id = static_cast<unsigned>(run.opt.ranged("table", 1.0, 1.0, 255.0, true));
  const LogTable* found = log.find(id);
  if (found == nullptr) {
    std::string ids;
    for (const auto& tab : log.tables) ids += (ids.empty() ? "" : ", ") + std::to_string(tab.id);
    throw Stop{2, "--table " + std::to_string(id) + ": no such table in the stream (it holds " + ids + ")"};
  }
  run.out.text = csv(*found);
}

}  // namespace

const Command& decode_command() {
  static const Command c{
      "decode",
      "ptp_tune decode: a captured log stream (ptp/runtime/log_frame.hpp frames, e.g. from a UART) -> CSV\n"
      "  --in FILE     the raw bytes;  --out FILE.csv   the header's columns, one row per record\n"
      "  --table N     the table whose frames carry number N (1..255, one per experiment; 1)\n"
      "  damaged frames (a lost or flipped byte) are skipped and counted on stderr",
      {"table"},
      {},
      run};
  return c;
}

}  // namespace tune
