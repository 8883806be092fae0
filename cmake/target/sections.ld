/* SPDX-License-Identifier: MIT */
/* ptp's sections for Cortex-M images (the target kit): a memory script defines the regions
   FLASH (code) and RAM (data, stack) and the symbol _min_stack (the RAM to leave free for the
   stack), then INCLUDEs this file (memory.ld.in, or the examples' mps2.ld, mps2_an505.ld,
   stm32f405.ld). startup.cpp uses the symbols defined here. */
ENTRY(Reset_Handler)

SECTIONS
{
  /* the 16 core vectors (startup.cpp), then a board's interrupt vectors if it has any */
  .vectors : { KEEP(*(.vectors)) KEEP(*(.vectors_irq)) } > FLASH
  .text : { *(.text*) *(.rodata*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  .init_array : {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH
  _sidata = LOADADDR(.data);
  /* *(.ramfunc*): functions marked PTP_HOT (ptp/core/placement.hpp) run from RAM, copied with .data */
  .data : { . = ALIGN(4); _sdata = .; *(.data*) *(.ramfunc*) . = ALIGN(4); _edata = .; } > RAM AT> FLASH
  .bss (NOLOAD) : { . = ALIGN(4); _sbss = .; *(.bss*) *(COMMON) . = ALIGN(4); _ebss = .; } > RAM
  _estack = ORIGIN(RAM) + LENGTH(RAM);
  ASSERT(_estack - _ebss >= _min_stack, "not enough RAM left for the stack")
}
