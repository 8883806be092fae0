// SPDX-License-Identifier: MIT
// Host-only helpers for the ptp demos: key = value parameter files and --set flags, CSV traces
// and a small JSON writer. (Examples may use the full standard library; include/ptp may not.)
#pragma once

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace host {

/// Parameters as key -> value, from files ("key = value", '#' comments) and --set key=value.
class ParamSet {
 public:
  /// Parse one "key = value" line; false with a message naming `where` on a malformed line.
  bool parse_line(const std::string& line, const std::string& where, std::string& err) {
    std::string s = line.substr(0, line.find('#'));
    const auto trim = [](std::string t) {
      const auto b = t.find_first_not_of(" \t\r\n");
      if (b == std::string::npos) return std::string{};
      return t.substr(b, t.find_last_not_of(" \t\r\n") - b + 1);
    };
    s = trim(s);
    if (s.empty()) return true;
    const auto eq = s.find('=');
    if (eq == std::string::npos) {
      err = where + ": expected 'key = value', got '" + s + "'";
      return false;
    }
    const std::string k = trim(s.substr(0, eq)), v = trim(s.substr(eq + 1));
    if (k.empty() || v.empty()) {
      err = where + ": empty key or value in '" + s + "'";
      return false;
    }
    // a key twice in one file is a mistake, never a silent "the last one wins"; --set (and the
    // demos' own overrides) may replace a file's value
    const auto source = [](const std::string& w) { return w.substr(0, w.rfind(':')); };
    if (const auto it = values_.find(k); it != values_.end() && where.find(':') != std::string::npos &&
                                         source(it->second.second) == source(where)) {
      err = where + ": '" + k + "' given twice (first at " + it->second.second + ")";
      return false;
    }
    values_[k] = {v, where};
    return true;
  }
  bool load_file(const std::string& path, std::string& err) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {  // an ifstream opens one, and reads nothing
      err = path + ": is a directory, not a machine file";
      return false;
    }
    std::ifstream in(path);
    if (!in) {
      err = path + ": cannot open";
      return false;
    }
    std::string line;
    for (int n = 1; std::getline(in, line); ++n)
      if (!parse_line(line, path + ":" + std::to_string(n), err)) return false;
    return true;
  }
  /// Read a number into `out` if the key is present; false (with err) if it is not a number.
  bool get(const std::string& key, double& out, std::string& err) {
    const auto it = values_.find(key);
    if (it == values_.end()) return true;
    used_[key] = true;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(it->second.first.c_str(), &end);
    if (end == it->second.first.c_str() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
      err = it->second.second + ": '" + key + "' needs a finite number, got '" + it->second.first + "'";
      return false;
    }
    out = v;
    return true;
  }
  template <class Int>
  bool get_int(const std::string& key, Int& out, std::string& err) {
    double d = static_cast<double>(out);
    if (!get(key, d, err)) return false;
    const double hi = std::min(1e9, static_cast<double>(std::numeric_limits<Int>::max()));
    if (d != std::floor(d) || d < 0 || d > hi) {
      err = key + ": needs a whole number in [0, " + std::to_string(static_cast<long long>(hi)) + "]";
      return false;
    }
    out = static_cast<Int>(d);
    return true;
  }
  /// Read a flag (true/false, 1/0) into `out` if the key is present.
  bool get_bool(const std::string& key, bool& out, std::string& err) {
    const auto it = values_.find(key);
    if (it == values_.end()) return true;
    used_[key] = true;
    const std::string& v = it->second.first;
    if (v == "true" || v == "1") {
      out = true;
    } else if (v == "false" || v == "0") {
      out = false;
    } else {
      err = it->second.second + ": '" + key + "' needs true/false or 1/0, got '" + v + "'";
      return false;
    }
    return true;
  }
  [[nodiscard]] bool has(const std::string& key) const { return values_.count(key) != 0; }
  /// Where a key was given ("file:line" or "--set"), for messages that name two keys.
  [[nodiscard]] std::string where(const std::string& key) const {
    const auto it = values_.find(key);
    return it == values_.end() ? std::string("default") : it->second.second;
  }
  /// Every key given, in order.
  [[nodiscard]] std::vector<std::string> keys() const {
    std::vector<std::string> k;
    for (const auto& kv : values_) k.push_back(kv.first);
    return k;
  }
  /// Keys given but never read: most likely typos.
  [[nodiscard]] std::vector<std::string> unused() const {
    std::vector<std::string> u;
    for (const auto& [k, v] : values_)
      if (!used_.count(k)) u.push_back(k + " (" + v.second + ")");
    return u;
  }

 private:
  std::map<std::string, std::pair<std::string, std::string>> values_;
  std::map<std::string, bool> used_;
};

/// Write a whole file and check that every byte arrived.
inline bool write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream o(path, std::ios::binary);
  return o && (o << text) && o.flush();
}
/// The same, or the program ends with exit status 2 and the path named: a demo never says
/// "written" about a file it could not write.
inline void write_or_exit(const char* prog, const std::filesystem::path& path, const std::string& text) {
  if (!write_text(path, text)) {
    std::fprintf(stderr, "%s%scannot write %s\n", prog != nullptr ? prog : "", prog != nullptr ? ": " : "",
                 path.string().c_str());
    std::exit(2);
  }
}
/// A directory for output files, created if missing; false (with err) when it cannot be.
inline bool output_dir(const std::string& dir, std::string& err) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) {
    err = dir + ": cannot create the output directory" + (ec ? " (" + ec.message() + ")" : std::string());
    return false;
  }
  return true;
}

/// Columns of equal length written as one CSV file.
class Csv {
 public:
  Csv& col(std::string name, const std::vector<double>& v) {
    cols_.emplace_back(std::move(name), &v);
    return *this;
  }
  /// Write the file; a file that cannot be written ends the program (exit status 2, the path named).
  bool write(const std::filesystem::path& file) const {
    std::ostringstream out;
    for (std::size_t i = 0; i < cols_.size(); ++i) out << (i ? "," : "") << cols_[i].first;
    out << '\n';
    std::size_t n = 0;
    for (const auto& c : cols_) n = std::max(n, c.second->size());
    char buf[64];
    for (std::size_t r = 0; r < n; ++r) {
      for (std::size_t i = 0; i < cols_.size(); ++i) {
        const auto& v = *cols_[i].second;
        std::snprintf(buf, sizeof buf, "%.9g", r < v.size() ? v[r] : NAN);
        out << (i ? "," : "") << buf;
      }
      out << '\n';
    }
    write_or_exit(nullptr, file, out.str());
    return true;
  }

 private:
  std::vector<std::pair<std::string, const std::vector<double>*>> cols_;
};

/// A minimal JSON writer: objects and arrays by hand, numbers with enough digits.
class Json {
 public:
  Json& begin_object(const char* key = nullptr) { return open(key, '{'); }
  Json& end_object() { return close('}'); }
  Json& begin_array(const char* key = nullptr) { return open(key, '['); }
  Json& end_array() { return close(']'); }
  Json& num(const char* key, double v) {
    sep(key);
    char buf[48];
    if (std::isfinite(v))
      std::snprintf(buf, sizeof buf, "%.6g", v);
    else
      std::snprintf(buf, sizeof buf, "null");
    s_ << buf;
    return *this;
  }
  Json& str(const char* key, const std::string& v) {
    sep(key);
    s_ << '"' << v << '"';
    return *this;
  }
  [[nodiscard]] std::string text() const { return s_.str() + "\n"; }

 private:
  Json& open(const char* key, char c) {
    sep(key);
    s_ << c;
    first_.push_back(true);
    return *this;
  }
  Json& close(char c) {
    first_.pop_back();
    s_ << c;
    return *this;
  }
  void sep(const char* key) {
    if (!first_.empty()) {
      if (!first_.back()) s_ << ", ";
      first_.back() = false;
    }
    if (key != nullptr) s_ << '"' << key << "\": ";
  }
  std::ostringstream s_;
  std::vector<bool> first_;
};

}  // namespace host

namespace host {

/// The options every ptp demo takes: --config FILE, --set k=v, --csv DIR, --json FILE, --quick,
/// --help. Demo-specific options go to `extra(arg, next)`, which returns true when it used the
/// argument (`next()` yields its value). Returns -1 to go on, or the exit code (0 after --help,
/// 2 on an error, with the message printed).
struct DemoArgs {
  ParamSet params;
  std::string csv_dir, json_file;
  bool quick{false};
};
template <class Extra, class Usage>
int parse_demo_args(const char* prog, int argc, char** argv, DemoArgs& out, Extra&& extra, Usage&& usage) {
  std::string err;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    bool missing = false;
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        missing = true;
        return {};
      }
      return argv[++i];
    };
    bool ok = true;
    if (a == "--help" || a == "-h") {
      usage();
      return 0;
    } else if (a == "--config") {
      ok = out.params.load_file(next(), err);
    } else if (a == "--set") {
      ok = out.params.parse_line(next(), "--set", err);
    } else if (a == "--csv") {
      out.csv_dir = next();
    } else if (a == "--json") {
      out.json_file = next();
    } else if (a == "--quick") {
      out.quick = true;
    } else if (!extra(a, next, err)) {
      if (err.empty()) err = "unknown argument '" + a + "'";
      ok = false;
    }
    if (missing) err = a + " needs a value";
    if (!ok || missing || !err.empty()) {
      std::fprintf(stderr, "%s: %s\n", prog, err.c_str());
      usage();
      return 2;
    }
  }
  // the outputs, before any work: a directory that cannot be made, a file in a missing directory
  if (!out.csv_dir.empty() && !output_dir(out.csv_dir, err)) {
    std::fprintf(stderr, "%s: --csv %s\n", prog, err.c_str());
    return 2;
  }
  if (!out.json_file.empty()) {
    const std::filesystem::path parent = std::filesystem::path(out.json_file).parent_path();
    std::error_code ec;
    if (std::filesystem::is_directory(out.json_file, ec) ||
        (!parent.empty() && !std::filesystem::is_directory(parent, ec))) {
      std::fprintf(stderr, "%s: --json %s: cannot write there (no such directory, or a directory)\n", prog,
                   out.json_file.c_str());
      return 2;
    }
  }
  return -1;
}

/// Render PNGs from a demo's CSV directory with tools/<script> when Debian's python3 with
/// matplotlib is there (the library needs neither); otherwise say how.
/// Runs one(i) for i = 0 .. n-1 (one returns true when item i passed). After each, a progress
/// line on stderr: the item's name(i), pass or FAIL, its seconds and an estimate of the time
/// left. Returns each item's seconds.
template <class One, class Name>
std::vector<double> run_with_progress(std::size_t n, One&& one, Name&& name) {
  std::vector<double> secs;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < n; ++i) {
    const auto t = std::chrono::steady_clock::now();
    const bool pass = one(i);
    const auto now = std::chrono::steady_clock::now();
    secs.push_back(std::chrono::duration<double>(now - t).count());
    const double spent = std::chrono::duration<double>(now - t0).count();
    const double left = spent / static_cast<double>(i + 1) * static_cast<double>(n - i - 1);
    std::fprintf(stderr, "  [%zu/%zu] %-20s %s in %.1f s; about %.0f s left\n", i + 1, n, name(i),
                 pass ? "pass" : "FAIL", secs.back(), left);
  }
  return secs;
}

/// Prints every failure of every row ("  <name>: <failure>", rows with .name and .fails) and
/// returns how many rows failed.
template <class Rows>
std::size_t print_failures(const Rows& rows) {
  std::size_t failed = 0;
  for (const auto& r : rows)
    if (!r.fails.empty()) {
      ++failed;
      for (const auto& f : r.fails) std::printf("  %s: %s\n", r.name.c_str(), f.c_str());
    }
  return failed;
}

inline void run_plot_script(const char* prog, const std::string& source_dir, const std::string& script,
                            const std::string& dir) {
  std::fflush(stdout);
  const std::string plot = source_dir + "/tools/" + script;
  if (std::filesystem::exists("/usr/bin/python3") && std::filesystem::exists(plot) &&
      std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0) {
    const std::string cmd = "/usr/bin/python3 '" + plot + "' '" + dir + "'";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "%s: the plot script failed\n", prog);
  } else {
    std::printf("PNG plots need Debian's python3-matplotlib: /usr/bin/python3 %s %s\n", plot.c_str(),
                dir.c_str());
  }
}

}  // namespace host
