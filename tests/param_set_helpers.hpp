// SPDX-License-Identifier: MIT
// A host::ParamSet from --set lines, for the tests of the demos' key readers.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "../examples/common/host_io.hpp"

inline host::ParamSet keys(std::initializer_list<const char*> lines) {
  host::ParamSet ps;
  std::string err;
  for (const char* l : lines) EXPECT_TRUE(ps.parse_line(l, "--set", err)) << err;
  return ps;
}
