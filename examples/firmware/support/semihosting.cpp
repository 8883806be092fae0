// SPDX-License-Identifier: MIT
// The examples' platform on the QEMU boards: fw::write and fw::exit through ARM semihosting (the
// output and the exit status of a test run), and the kit's handlers overridden so that a fault
// or an unexpected exception ends the run with "FAULT" and status 3 instead of hanging. The
// startup itself is the target kit's (cmake/target/startup.cpp); main's return reaches
// ptp_exit and so fw::exit.
#include <cstdint>

#include "platform.hpp"

namespace {
// ARM semihosting: bkpt 0xAB with the operation in r0 and the argument in r1.
std::uintptr_t semihost(std::uintptr_t op, const void* arg) noexcept {
  register std::uintptr_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
constexpr std::uintptr_t SYS_WRITE0 = 0x04, SYS_EXIT_EXTENDED = 0x20, ADP_Stopped_ApplicationExit = 0x20026;

void fault() {
  fw::write("FAULT\n");
  fw::exit(3);
}
}  // namespace

// weak: a board example brings its own (fw_board: USART1 and a system reset)
__attribute__((weak)) void fw::write(const char* s) noexcept { (void)semihost(SYS_WRITE0, s); }
__attribute__((weak)) void fw::exit(int code) noexcept {
  const std::uintptr_t block[2] = {ADP_Stopped_ApplicationExit, static_cast<std::uintptr_t>(code)};
  (void)semihost(SYS_EXIT_EXTENDED, block);
  for (;;) {
  }
}

extern "C" {
void ptp_exit(int code) { fw::exit(code); }
void Default_Handler() { fault(); }
void NMI_Handler() { fault(); }
void HardFault_Handler() { fault(); }
void MemManage_Handler() { fault(); }
void BusFault_Handler() { fault(); }
void UsageFault_Handler() { fault(); }
}
