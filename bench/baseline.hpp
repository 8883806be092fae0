// SPDX-License-Identifier: MIT
// The baseline for the ratios: the same algorithms written "the usual way" — a virtual block
// interface, runtime-sized std::vector buffers, double everywhere, blocks owned through
// unique_ptr in a std::vector. Host only (this is what ptp avoids).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace baseline {

struct Input {
  double x_ref, x_meas, error, ref_rate, velocity;
  const std::vector<double>* window;  // x_r(k - past + 1) ... x_r(k + future)
};

class Block {
 public:
  virtual ~Block() = default;
  virtual double step(const Input& in) = 0;
};

class P : public Block {
 public:
  explicit P(double kp) : kp_(kp) {}
  double step(const Input& in) override { return kp_ * in.error; }

 private:
  double kp_;
};

class Fir : public Block {
 public:
  Fir(std::vector<double> w, std::size_t offset) : w_(std::move(w)), offset_(offset) {}
  double step(const Input& in) override {
    double s = 0;
    for (std::size_t i = 0; i < w_.size(); ++i) s += w_[i] * (*in.window)[offset_ + i];
    return s;
  }

 private:
  std::vector<double> w_;
  std::size_t offset_;
};

class FirIncrement : public Block {
 public:
  FirIncrement(std::vector<double> c, std::size_t offset) : c_(std::move(c)), offset_(offset) {}
  double step(const Input& in) override {
    double s = 0;
    for (std::size_t i = 0; i < c_.size(); ++i)
      s += c_[i] * ((*in.window)[offset_ + i] - (*in.window)[offset_ + i - 1]);
    return s;
  }

 private:
  std::vector<double> c_;
  std::size_t offset_;
};

class Smc : public Block {
 public:
  Smc(double lambda, double delta, double fmax) : l_(lambda), d_(delta), f_(fmax) {}
  double step(const Input& in) override {
    const double de = primed_ ? (in.x_ref - pr_) - (in.x_meas - pm_) : 0.0;
    pr_ = in.x_ref;
    pm_ = in.x_meas;
    primed_ = true;
    const double p = de + l_ * in.error;
    return f_ * std::clamp(p / d_, -1.0, 1.0);
  }

 private:
  double l_, d_, f_, pr_{0}, pm_{0};
  bool primed_{false};
};

/// The window kept the usual way: a vector with a modulo-indexed write position.
class Window {
 public:
  explicit Window(std::size_t n) : buf_(n, 0.0), lin_(n, 0.0) {}
  void push(double x) {
    buf_[head_] = x;
    head_ = (head_ + 1) % buf_.size();
  }
  const std::vector<double>& linear() {
    for (std::size_t i = 0; i < buf_.size(); ++i) lin_[i] = buf_[(head_ + i) % buf_.size()];
    return lin_;
  }
  double at(std::size_t i) const { return buf_[(head_ + i) % buf_.size()]; }

 private:
  std::vector<double> buf_, lin_;
  std::size_t head_{0};
};

class Loop {
 public:
  void add(std::unique_ptr<Block> b) { blocks_.push_back(std::move(b)); }
  double step(const Input& in) {
    double u = 0;
    for (auto& b : blocks_) u += b->step(in);
    return u;
  }

 private:
  std::vector<std::unique_ptr<Block>> blocks_;
};

// NCTF the usual way: a runtime-sized table searched with std::upper_bound.
class NctTable {
 public:
  NctTable(std::vector<double> d, std::vector<double> f) : d_(std::move(d)), f_(std::move(f)) {}
  double rate(double e) const {
    const double a = std::fabs(e);
    auto it = std::upper_bound(d_.begin(), d_.end(), a);
    double f;
    if (it == d_.end())
      f = f_.back();
    else {
      const auto i = static_cast<std::size_t>(it - d_.begin());
      const double w = (a - d_[i - 1]) / (d_[i] - d_[i - 1]);
      f = f_[i - 1] + w * (f_[i] - f_[i - 1]);
    }
    return e < 0 ? f : -f;
  }

 private:
  std::vector<double> d_, f_;
};

// CM-NCTF the usual way: a chain of virtual stages, each transforming the previous output.
class Stage {
 public:
  virtual ~Stage() = default;
  virtual double step(double x, const Input& in) = 0;
};
class NctDeviation : public Stage {
 public:
  explicit NctDeviation(NctTable t) : t_(std::move(t)) {}
  double step(double, const Input& in) override { return (in.ref_rate - in.velocity) - t_.rate(in.error); }

 private:
  NctTable t_;
};
class PiFreeze : public Stage {
 public:
  PiFreeze(double kp, double ki, double lim, double period) : kp_(kp), ki_(ki), lim_(lim), T_(period) {}
  double step(double up, const Input&) override {
    const double u0 = kp_ * up, ui = ki_ * integ_;
    if (!(std::fabs(u0 + ui) > lim_ && up * ui >= 0)) integ_ += up * T_;
    return std::clamp(u0 + ui, -lim_, lim_);
  }

 private:
  double kp_, ki_, lim_, T_, integ_{0};
};
class Notch : public Stage {
 public:
  Notch(std::vector<double> c, double d_micro) : c_(std::move(c)), d_(d_micro) {}
  double step(double u, const Input& in) override {
    if (std::fabs(in.error) > d_ || std::fabs(in.ref_rate) > 0.0) return u;
    const double y = c_[0] * u + s1_;
    s1_ = c_[1] * u - c_[3] * y + s2_;
    s2_ = c_[2] * u - c_[4] * y;
    return y;
  }

 private:
  std::vector<double> c_;
  double d_, s1_{0}, s2_{0};
};
class Chain {
 public:
  void add(std::unique_ptr<Stage> s) { stages_.push_back(std::move(s)); }
  double step(const Input& in) {
    double x = 0;
    for (auto& s : stages_) x = s->step(x, in);
    return x;
  }

 private:
  std::vector<std::unique_ptr<Stage>> stages_;
};

}  // namespace baseline
