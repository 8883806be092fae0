// SPDX-License-Identifier: MIT
// The host side of platform.hpp: the same examples built for the PC print to stdout.
#include <cstdio>
#include <cstdlib>

#include "platform.hpp"

void fw::write(const char* s) noexcept { std::fputs(s, stdout); }
void fw::exit(int code) noexcept {
  std::fflush(stdout);
  std::exit(code);
}
