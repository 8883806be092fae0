// SPDX-License-Identifier: MIT
// Negative control for the M0+'s QEMU model: this image executes one ARMv7-M instruction (SDIV,
// given as its encoding, since an ARMv6-M assembler refuses it). On an ARMv6-M core it is
// undefined and the image must end in its HardFault handler ("FAULT", status 3); on ARMv7-M it
// divides. ctest firmware.v6m_model.m0plus runs it on the M0+'s board, so a board that ran v7-M
// code (as the M3 board that the M0+ images once ran on does) cannot pass for an ARMv6-M one.
#include <cstdint>

#include "../support/platform.hpp"

namespace {
std::int32_t sdiv(std::int32_t a, std::int32_t b) noexcept {
  std::int32_t r = 0;
  __asm__ volatile("mov r0, %1\n\tmov r1, %2\n\t.inst.w 0xfb90f0f1\n\tmov %0, r0"  // sdiv r0, r0, r1
                   : "=r"(r)
                   : "r"(a), "r"(b)
                   : "r0", "r1");
  return r;
}
volatile std::int32_t g_a = 84, g_b = 2;
}  // namespace

int main() {
  fw::metric("sdiv", sdiv(g_a, g_b));  // 42 where the instruction exists
  fw::write("v7m_probe: the ARMv7-M instruction ran\n");
  return 0;
}
