// SPDX-License-Identifier: MIT
// ptp's Cortex-M startup (the target kit, installed with the package): the vector table,
// Reset_Handler (.data copy, .bss zero, FPU enable, static constructors, main) and weak
// handlers. No semihosting and no ptp header: it runs on a board without a debugger.
//
// Override any handler by defining it (extern "C" void SysTick_Handler() { ... }). The interrupt
// vectors after the 16 core ones come from the application: a `.vectors_irq` section, placed
// right after this table by sections.ld, e.g.
//   __attribute__((section(".vectors_irq"), used)) void (*const irq[82])() = {...};
// When main returns, ptp_exit(code) runs: by default it sleeps forever; override it to reset,
// report, or (under a debugger or QEMU) exit through semihosting.
#include <cstdint>

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
// The program's main, by its symbol: C++ forbids a program to call main by name (Clang's -Wmain
// in hosted mode), and the startup is the one place that must.
int ptp_program_main() __asm__("main");

void Reset_Handler();
void Default_Handler();
void ptp_exit(int code);
void NMI_Handler() __attribute__((weak, alias("Default_Handler")));
void HardFault_Handler() __attribute__((weak, alias("Default_Handler")));
void MemManage_Handler() __attribute__((weak, alias("Default_Handler")));
void BusFault_Handler() __attribute__((weak, alias("Default_Handler")));
void UsageFault_Handler() __attribute__((weak, alias("Default_Handler")));
void SVC_Handler() __attribute__((weak, alias("Default_Handler")));
void DebugMon_Handler() __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler() __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler() __attribute__((weak, alias("Default_Handler")));
}

/// An exception nobody handles: stop here (a debugger shows where; the watchdog, if any, resets).
extern "C" __attribute__((weak)) void Default_Handler() {
  for (;;) {
  }
}
extern "C" __attribute__((weak)) void ptp_exit(int /*code*/) {
  for (;;) {
#if defined(__ARM_ARCH)
    __asm__ volatile("wfi");
#endif
  }
}

extern "C" void Reset_Handler() {
  for (std::uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
#if defined(__ARM_FP)
  auto* cpacr = reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  *cpacr = *cpacr | (0xFu << 20);  // CP10, CP11: full access, before the first VFP instruction
  __asm__ volatile("dsb\n isb" ::: "memory");
#endif
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  ptp_exit(ptp_program_main());
}

__attribute__((section(".vectors"), used)) void (*const g_ptp_core_vectors[16])() = {
    reinterpret_cast<void (*)()>(&_estack),
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    SVC_Handler,
    DebugMon_Handler,
    nullptr,
    PendSV_Handler,
    SysTick_Handler};
