/* SPDX-License-Identifier: MIT */
/* Linker script for the STM32F405 (and QEMU's netduinoplus2): 1 MiB flash at 0x08000000
   (aliased at 0, where the core reads its reset vector), 128 KiB SRAM at 0x20000000 (SRAM1 +
   SRAM2; QEMU models 192 KiB but the chip has 128). The 64 KiB CCM at 0x10000000 is not modelled
   by QEMU and not used. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
_min_stack = 4K;
INCLUDE sections.ld  /* cmake/target/sections.ld (the target kit) */
