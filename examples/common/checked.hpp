// SPDX-License-Identifier: MIT
// Status checks for the host demos: their parameters are their own constants or come from a
// design step, so a rejection means a bug or a failed design. It is reported with the block,
// the field and the element, and the demo stops (exit 2) instead of running with a block that
// is not configured.
#pragma once

#include <ptp/core/status.hpp>

#include <cstdio>
#include <cstdlib>

namespace ptp_examples {

/// Stop on an error status (warnings pass: the values were accepted).
inline void require(ptp::Status s, const char* what) {
  if (!ptp::is_error(s)) return;
  std::fprintf(stderr, "error: %s: %s\n", what, ptp::to_string(s));
  std::exit(2);
}

/// Configure a block and stop if it rejects the set, naming the field that was wrong.
template <class Block>
void configure(Block& b, const typename Block::Params& p) {
  if (!ptp::is_error(b.set_params(p))) return;
  const ptp::ErrorInfo& e = b.last_error();
  std::fprintf(stderr, "error: %s.%s", e.where, e.field);
  if (e.index >= 0) std::fprintf(stderr, "[%d]", e.index);
  std::fprintf(stderr, ": %s\n", ptp::to_string(e.status));
  std::exit(2);
}

}  // namespace ptp_examples
