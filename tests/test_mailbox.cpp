// SPDX-License-Identifier: MIT
// Mailbox (interrupt-safe hand-over of a coefficient set) and the bumpless adopt() of PiFreeze
// and PidAntiWindup, for float, double and Q15.16.
#include <ptp/paper2/pi_freeze.hpp>
#include <ptp/paper2/pid_anti_windup.hpp>
#include <ptp/runtime/mailbox.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>

#include "scalar_helpers.hpp"

namespace {

using ptp::test::d;
using ptp::test::t;
using Q16 = ptp::fixed<std::int32_t, 16>;

// A set whose every field the writer derives from one serial number, and a checksum over them:
// a reader that saw fields of two different sets would find them disagree.
struct Set {
  std::array<std::uint32_t, 12> field{};
  std::uint32_t checksum{0};
};
std::uint32_t value_of(std::uint32_t serial, std::size_t i) {
  return serial * 2654435761u + static_cast<std::uint32_t>(i);
}
std::uint32_t checksum_of(const Set& s) {
  std::uint32_t c = 0x9E3779B9u;
  for (const std::uint32_t f : s.field) c = (c ^ f) * 16777619u;
  return c;
}
// the serial of a complete set, or -1 for a mix
long serial_of(const Set& s) {
  if (checksum_of(s) != s.checksum) return -1;
  const std::uint32_t serial = (s.field[0]) * 244002641u;  // 2654435761^-1 mod 2^32
  for (std::size_t i = 0; i < s.field.size(); ++i)
    if (s.field[i] != value_of(serial, i)) return -1;
  return static_cast<long>(serial);
}

TEST(Mailbox, NothingToTakeBeforeAPublish) {
  ptp::Mailbox<Set> box;
  Set out;
  EXPECT_FALSE(box.pending());
  EXPECT_FALSE(box.take(out));
  EXPECT_EQ(box.published(), 0u);
}

// The writer is "interrupted" before and after every single field it writes and around the
// publish: at each of those points the reader (the control interrupt) runs take(). It must only
// ever adopt a complete set, each set at most once, in the order published, and the newest one
// as soon as it is published.
TEST(Mailbox, ReaderInterruptingTheWriterAnywhereSeesOnlyCompleteSets) {
  ptp::Mailbox<Set> box;
  Set live;               // what the interrupt runs with
  long live_serial = -2;  // nothing adopted yet
  long newest_published = -2;
  int adoptions = 0, points = 0;
  auto interrupt = [&] {
    ++points;
    Set got;
    if (!box.take(got)) return;
    const long s = serial_of(got);
    ASSERT_GE(s, 0) << "a mix of two sets was adopted";
    ASSERT_GT(s, live_serial) << "an old set came back";
    EXPECT_EQ(s, newest_published) << "not the newest published set";
    live = got;
    live_serial = s;
    ++adoptions;
  };
  constexpr std::uint32_t kSets = 200;
  for (std::uint32_t serial = 0; serial < kSets; ++serial) {
    Set& slot = box.stage();
    for (std::size_t i = 0; i < slot.field.size(); ++i) {
      interrupt();
      slot.field[i] = value_of(serial, i);
      interrupt();
    }
    slot.checksum = checksum_of(slot);
    interrupt();
    box.publish();
    newest_published = static_cast<long>(serial);
    interrupt();  // adopts it here
    EXPECT_EQ(live_serial, newest_published);
    if (serial % 3 == 0) interrupt();  // nothing new: no adoption
  }
  EXPECT_EQ(adoptions, static_cast<int>(kSets));
  EXPECT_GT(points, static_cast<int>(kSets * 25));
  EXPECT_FALSE(box.pending());
}

// Two publishes between two interrupts: the reader skips the older one and takes the newest.
TEST(Mailbox, PublishesBetweenTwoSamplesGiveTheNewest) {
  ptp::Mailbox<Set> box;
  for (std::uint32_t serial = 1; serial <= 3; ++serial) {
    Set s;
    for (std::size_t i = 0; i < s.field.size(); ++i) s.field[i] = value_of(serial, i);
    s.checksum = checksum_of(s);
    box.publish(s);
  }
  Set out;
  ASSERT_TRUE(box.take(out));
  EXPECT_EQ(serial_of(out), 3);
  EXPECT_FALSE(box.take(out));
  EXPECT_EQ(box.published(), 3u);
}

template <class T>
class AdoptTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(AdoptTest, Types);

// At rest with a steady input (a holding current against friction), KP and KI change 4x and
// 3x. With adopt() the command after the change differs from the one before only by the sample's
// integration between them (KI T x with the old KI, which the last step added); set_params
// (bumpless for KI only) moves it by the change of KP x on top, which this test would catch.
TYPED_TEST(AdoptTest, PiFreezeAdoptKeepsTheCommand) {
  using T = TypeParam;
  const ptp::PiFreezeParams p1{.kp = 0.5, .ki_per_s = 20.0, .output_limit = 5.0, .sample_rate_hz = 5000.0};
  ptp::PiFreezeParams p2 = p1;
  p2.kp = 2.0;
  p2.ki_per_s = 60.0;
  const T x = t<T>(0.8);
  for (const bool bumpless : {true, false}) {
    auto pi = ptp::test::configured<ptp::PiFreeze<T>>(p1);
    for (int k = 0; k < 200; ++k) (void)pi.step(x);  // ui = 0.64: below the limit
    const double before = d(pi.step(x));
    const auto staged = ptp::test::configured<ptp::PiFreeze<T>>(p2);  // the main loop's design
    if (bumpless)
      ASSERT_EQ(pi.adopt(staged.coefficients()), ptp::Status::ok);
    else
      ASSERT_EQ(pi.set_params(p2), ptp::Status::ok);
    const double after = d(pi.step(x));
    const double one_sample = 20.0 / 5000.0 * 0.8;  // KI T x: the last step's integration
    if (bumpless)
      EXPECT_NEAR(after - before, one_sample, ptp::test::tol<T>(4.0, 64.0)) << "command jumped";
    else
      EXPECT_NEAR(after - before, (2.0 - 0.5) * 0.8 + one_sample, ptp::test::tol<T>(4.0, 64.0));
    EXPECT_NEAR(d(pi.coefficients().data().kp), 2.0, ptp::test::tol<T>());  // the new gains are in use
  }
}

TYPED_TEST(AdoptTest, PiFreezeRefusesASetNoBlockMade) {
  using T = TypeParam;
  auto pi = ptp::test::configured<ptp::PiFreeze<T>>(
      {.kp = 1.0, .ki_per_s = 1.0, .output_limit = 2.0, .sample_rate_hz = 100.0});
  const typename ptp::PiFreeze<T>::Coefficients none{};
  EXPECT_FALSE(none.valid());
  EXPECT_EQ(pi.adopt(none), ptp::Status::not_ready);
  EXPECT_NEAR(d(pi.coefficients().data().kp), 1.0, ptp::test::tol<T>());  // unchanged
  const ptp::PiFreeze<T> unconfigured;
  EXPECT_EQ(pi.adopt(unconfigured.coefficients()), ptp::Status::not_ready);
}

TYPED_TEST(AdoptTest, PidAntiWindupAdoptKeepsTheCommand) {
  using T = TypeParam;
  const ptp::PidAntiWindupParams p1{
      .kp = 0.5, .ki_per_s = 20.0, .kd = 0.01, .output_limit = 5.0, .sample_rate_hz = 5000.0};
  ptp::PidAntiWindupParams p2 = p1;
  p2.kp = 1.5;
  p2.kd = 0.05;
  p2.ki_per_s = 40.0;
  auto pid = ptp::test::configured<ptp::PidAntiWindup<T>>(p1);
  const T e = t<T>(0.4), v = t<T>(2.0);
  for (int k = 0; k < 200; ++k) (void)pid.step(e, v);
  const double before = d(pid.step(e, v));
  const auto staged = ptp::test::configured<ptp::PidAntiWindup<T>>(p2);
  ASSERT_EQ(pid.adopt(staged.coefficients()), ptp::Status::ok);
  const double after = d(pid.step(e, v));
  EXPECT_NEAR(after - before, 20.0 / 5000.0 * 0.4, ptp::test::tol<T>(4.0, 64.0));  // KI T e
  EXPECT_EQ(pid.adopt(typename ptp::PidAntiWindup<T>::Coefficients{}), ptp::Status::not_ready);
}

// The whole path: the main loop designs on a staging block and publishes its coefficients, the
// interrupt takes and adopts them between two steps.
TYPED_TEST(AdoptTest, ThroughTheMailbox) {
  using T = TypeParam;
  using Pi = ptp::PiFreeze<T>;
  ptp::Mailbox<typename Pi::Coefficients> box;
  auto live =
      ptp::test::configured<Pi>({.kp = 0.5, .ki_per_s = 20.0, .output_limit = 5.0, .sample_rate_hz = 5000.0});
  Pi staging;
  double last = 0.0;
  for (int k = 0; k < 3000; ++k) {
    if (k % 500 == 250) {  // main loop: a new design
      ASSERT_EQ(staging.set_params({.kp = 0.5 + 0.001 * k,
                                    .ki_per_s = 20.0 + 0.01 * k,
                                    .output_limit = 5.0,
                                    .sample_rate_hz = 5000.0}),
                ptp::Status::ok);
      box.publish(staging.coefficients());
    }
    typename Pi::Coefficients c;  // interrupt: adopt at the sample boundary, then step
    if (box.take(c)) {
      ASSERT_EQ(live.adopt(c), ptp::Status::ok);
    }
    const double u = d(live.step(t<T>(0.3)));
    if (k > 0) {
      EXPECT_LT(std::fabs(u - last), 0.01) << "step " << k;  // no jump at any change
    }
    last = u;
  }
  EXPECT_NEAR(d(live.coefficients().data().kp), 0.5 + 0.001 * 2750, ptp::test::tol<T>(4.0));
}

}  // namespace
