/* SPDX-License-Identifier: MIT */
/* Linker script for the QEMU MPS2 AN505 board (Cortex-M33). It resets in Secure state with the
   vector table at 0x10000000 (SSRAM1, where code runs), data and stack in SSRAM2 at 0x38000000;
   the SAU is off, so everything is Secure. Same sizes as mps2.ld, so every core has the same room. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x10000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x38000000, LENGTH = 16K
}
_min_stack = 4K;
INCLUDE sections.ld  /* cmake/target/sections.ld (the target kit) */
