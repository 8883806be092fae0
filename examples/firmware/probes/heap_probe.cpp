// SPDX-License-Identifier: MIT
// Negative control: a firmware image that allocates must not link (the --wrap guard).
#include <cstdlib>

#include "../support/platform.hpp"

int main() {
  void* volatile p = std::malloc(16);
  return p != nullptr ? 0 : 1;
}
