// Minimal Cortex-M startup for the QEMU MPS2 boards: vector table, .data/.bss initialisation,
// FPU enable (M4F/M7: CPACR, before the first VFP instruction or the core faults with NOCP),
// static constructors, main(), then a semihosting exit with main's return value.
#include <cstdint>

#include "platform.hpp"

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
// The program's main, by its symbol: C++ forbids a program to call main by name (Clang's -Wmain
// in hosted mode), and the startup is the one place that must.
int ptp_program_main() __asm__("main");
void Reset_Handler();
void Fault_Handler();
}

namespace {
// ARM semihosting: bkpt 0xAB with the operation in r0 and the argument in r1.
std::uintptr_t semihost(std::uintptr_t op, const void* arg) noexcept {
  register std::uintptr_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
constexpr std::uintptr_t SYS_WRITE0 = 0x04, SYS_EXIT_EXTENDED = 0x20, ADP_Stopped_ApplicationExit = 0x20026;
}  // namespace

// weak: a board example brings its own (fw_board: USART1 and a system reset)
__attribute__((weak)) void fw::write(const char* s) noexcept { (void)semihost(SYS_WRITE0, s); }
__attribute__((weak)) void fw::exit(int code) noexcept {
  const std::uintptr_t block[2] = {ADP_Stopped_ApplicationExit, static_cast<std::uintptr_t>(code)};
  (void)semihost(SYS_EXIT_EXTENDED, block);
  for (;;) {
  }
}

extern "C" void Fault_Handler() {
  fw::write("FAULT\n");
  fw::exit(3);
}

extern "C" void Reset_Handler() {
  for (std::uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
#if defined(__ARM_FP)
  auto* cpacr = reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  *cpacr = *cpacr | (0xFu << 20);  // CP10, CP11: full access
  __asm__ volatile("dsb\n isb" ::: "memory");
#endif
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  fw::exit(ptp_program_main());
}

__attribute__((section(".vectors"), used)) void (*const g_vectors[16])() = {
    reinterpret_cast<void (*)()>(&_estack),
    Reset_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    Fault_Handler,
    Fault_Handler,
    nullptr,
    Fault_Handler,
    Fault_Handler};
