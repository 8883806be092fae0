// SPDX-License-Identifier: MIT
// ptp_no_double: proves from a firmware image's disassembly that no function reachable from its
// control interrupt calls a soft-double routine.
//
//   arm-none-eabi-objdump -d -t --no-show-raw-insn image.elf > image.dis
//   ptp_no_double image.dis ROOT [ROOT ...]
//
// A ROOT is a regular expression matched against whole function names (mangled, as objdump
// prints them): every function it matches is a root, and it must match at least one.
// The listing must carry the symbol table (-t): a function's body ends at its symbol's size, so
// the fill between functions (LLD pads Thumb code with 0xd4d4, which disassembles as a branch)
// and literal pools past the end are not read as instructions. Every function of the listing is
// a node; a direct call (bl, blx <sym>) or a branch to another
// function (a tail call) is an edge. From the roots (the interrupt handler, and the functions it
// reaches only through a pointer: the error hook) every reachable function is visited; an
// indirect call (blx rN, bx rN other than lr) is counted and listed, since its target cannot be
// read from the code. A reachable function whose name is a soft-double routine of libgcc
// (__aeabi_d*, __aeabi_*2d, __adddf3, __muldf3, __extendsfdf2, __fixdfsi, ... : a name that ends
// in "df" with an optional digit, or starts with __aeabi_d) fails the check, with the path that
// reaches it. A root that is not in the listing fails too (a renamed handler must not pass).
// Exit 0: none reachable; 1: found (or a root missing); 2: bad usage or input.
// GCC 12 reports a -Wmaybe-uninitialized inside libstdc++'s <regex> at -O1 with the sanitizers
// (GCC bug 105616, a false positive: std::regex of any pattern at -O1 -fsanitize=address); this
// host tool is not ptp's code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

bool soft_double(const std::string& name) {
  static const std::regex aeabi("^__aeabi_(d[a-z0-9]+|[a-z0-9]+2d|[a-z0-9]+2dz)$");
  static const std::regex libgcc("^__[a-z]+df[0-9]?$|^__[a-z]+df[a-z0-9]+$");  // __adddf3, __extendsfdf2
  return std::regex_match(name, aeabi) || std::regex_match(name, libgcc);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: ptp_no_double LISTING ROOT [ROOT ...]\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::fprintf(stderr, "ptp_no_double: cannot read %s\n", argv[1]);
    return 2;
  }
  // "08000290 <name>:" opens a function; "  8000296:\tbl\t8000300 <callee>" is an instruction
  // "08004920 l     F .text\t0000003c name" is a function symbol with its size
  const std::regex head("^([0-9a-f]+) <([^>]+)>:$");
  const std::regex insn("^ *([0-9a-f]+):\\s+([a-z][a-z0-9.]*)\\s*([^<;]*)(<([^>+]+)(\\+0x[0-9a-f]+)?>)?");
  const std::regex symbol("^([0-9a-f]+) .{6}F \\S+\\s+([0-9a-f]+) (.+)$");
  std::map<std::string, std::set<std::string>> calls;
  std::map<std::string, std::vector<std::string>> indirect;
  std::map<std::string, unsigned long> size_of;
  std::string fn, line;
  unsigned long end = 0;  // the current function's end address (start + its symbol's size)
  std::size_t functions = 0, past_end = 0;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, symbol)) {
      size_of[m[3]] = std::stoul(m[2], nullptr, 16);
      continue;
    }
    if (std::regex_match(line, m, head)) {
      fn = m[2];
      calls[fn];
      ++functions;
      const auto s = size_of.find(fn);
      // a label without a sized symbol (or of size 0, as assembly may leave it): up to the next label
      end = s == size_of.end() || s->second == 0 ? ~0UL : std::stoul(m[1], nullptr, 16) + s->second;
      continue;
    }
    if (fn.empty() || !std::regex_search(line, m, insn)) continue;
    if (std::stoul(m[1], nullptr, 16) >= end) {
      ++past_end;
      continue;
    }
    std::string op = m[2];
    const std::string args = m[3], target = m[5];
    if (op.size() > 2 && (op.ends_with(".n") || op.ends_with(".w"))) op.resize(op.size() - 2);
    static const std::regex branch(
        "^(b|bl|blx|bx|cbz|cbnz|b(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al))$");
    if (!std::regex_match(op, branch)) continue;
    if (!target.empty()) {
      if (target != fn) calls[fn].insert(target);
    } else if ((op == "blx" || op == "bx") && args.find("lr") == std::string::npos) {
      indirect[fn].push_back(op + " " + args);
    }
  }
  if (functions == 0) {
    std::fprintf(stderr, "ptp_no_double: no function in %s (not an objdump -d listing?)\n", argv[1]);
    return 2;
  }
  if (size_of.empty()) {
    std::fprintf(stderr, "ptp_no_double: %s has no symbol table (run objdump -d -t)\n", argv[1]);
    return 2;
  }
  std::map<std::string, std::string> from;  // reached function -> the caller it was reached from
  std::vector<std::string> todo;
  int missing = 0;
  for (int i = 2; i < argc; ++i) {
    const std::regex r(argv[i]);
    int matched = 0;
    for (const auto& [f, callees] : calls) {
      if (!std::regex_match(f, r)) continue;
      ++matched;
      if (from.emplace(f, "").second) todo.push_back(f);
    }
    if (matched == 0) {
      std::fprintf(stderr, "ptp_no_double: no function matches the root %s\n", argv[i]);
      ++missing;
    }
  }
  while (!todo.empty()) {
    const std::string f = todo.back();
    todo.pop_back();
    for (const std::string& c : calls[f])
      if (from.emplace(c, f).second) todo.push_back(c);
  }
  int found = 0;
  for (const auto& [f, caller] : from) {
    if (!soft_double(f)) continue;
    ++found;
    std::string path = f;
    for (std::string at = caller; !at.empty(); at = from[at]) path = at + " -> " + path;
    std::printf("soft-double routine reachable: %s\n", path.c_str());
  }
  std::size_t n_indirect = 0;
  for (const auto& [f, sites] : indirect)
    if (from.count(f) != 0)
      for (const std::string& s : sites) {
        ++n_indirect;
        std::printf("indirect call in %s: %s (its targets are given as roots)\n", f.c_str(), s.c_str());
      }
  std::printf(
      "%zu functions reachable from the roots (of %zu), %zu indirect call sites, %d soft-double "
      "(%zu lines past a function's end skipped)\n",
      from.size(), functions, n_indirect, found, past_end);
  return found > 0 || missing > 0 ? 1 : 0;
}
