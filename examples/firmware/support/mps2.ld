/* SPDX-License-Identifier: MIT */
/* Linker script for the QEMU MPS2 boards AN385 (M3/M0+), AN386 (M4F) and AN500 (M7):
   code at 0x00000000, data at 0x20000000. 256 KiB / 16 KiB fit every one of them. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}
_min_stack = 4K;
INCLUDE sections.ld  /* cmake/target/sections.ld (the target kit) */
