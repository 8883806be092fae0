// SPDX-License-Identifier: MIT
// A firmware using ptp from its installed package: a PI configured at compile time, stepped in
// a SysTick interrupt (the kit's startup has weak handlers: defining SysTick_Handler is all it
// takes), its text on the board's UART, and a system reset at the end (QEMU -no-reboot exits).
// Board: QEMU mps2-an386 (CMSDK APB UART0 at 0x40004000).
#include <ptp/core/compile_time.hpp>
#include <ptp/paper2/pi_freeze.hpp>

#include <cstdint>

namespace {
volatile std::uint32_t& reg(std::uint32_t a) { return *reinterpret_cast<volatile std::uint32_t*>(a); }
constexpr std::uint32_t kUart = 0x40004000u;  // DATA +0, STATE +4 (bit 0: TX full), CTRL +8, BAUDDIV +0x10

void put(const char* s) {
  for (; *s != '\0'; ++s) {
    while ((reg(kUart + 4u) & 1u) != 0u) {
    }
    reg(kUart) = static_cast<unsigned char>(*s);
  }
}
void put_number(std::uint32_t v) {
  char b[12];
  int n = 0;
  do {
    b[n++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0u);
  char out[12];
  for (int i = 0; i < n; ++i) out[i] = b[n - 1 - i];
  out[n] = '\0';
  put(out);
}

using T = float;
constexpr ptp::PiFreezeParams kPi{.kp = 0.5, .ki_per_s = 20.0, .output_limit = 2.0, .sample_rate_hz = 1000.0};
constinit ptp::PiFreeze<T> g_pi = ptp::make_configured<ptp::PiFreeze<T>>(kPi);
volatile std::uint32_t g_ticks = 0;
volatile float g_u = 0.0f;
}  // namespace

// the control interrupt: 1 kHz from SysTick
extern "C" void SysTick_Handler() {
  g_u = g_pi.step(0.25f);
  g_ticks = g_ticks + 1u;
}

// where main's return goes (the kit's default sleeps): a system reset
extern "C" void ptp_exit(int) {
  reg(0xE000ED0Cu) = 0x05FA0004u;  // AIRCR: SYSRESETREQ
  for (;;) {
  }
}

int main() {
  reg(kUart + 0x10u) = 16u;        // BAUDDIV
  reg(kUart + 8u) = 1u;            // CTRL: TX enable
  reg(0xE000E014u) = 25000u - 1u;  // SysTick reload: 1 kHz at the board's 25 MHz
  reg(0xE000E018u) = 0u;
  reg(0xE000E010u) = 7u;  // CSR: enable, interrupt, processor clock
  while (g_ticks < 100u) {
  }
  reg(0xE000E010u) = 0u;
  put("ptp firmware consumer: ok ");
  put_number(static_cast<std::uint32_t>(g_u * 1e6f));  // 100 steps of 0.25: 0.125 + 0.495 = 0.62 -> 620000
  put("\n");
  return 0;
}
