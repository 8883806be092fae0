/* Linker script for the QEMU MPS2 boards (AN385 M3/M0+, AN386 M4F, AN500 M7):
   code at 0x00000000, data at 0x20000000. 256 KiB / 16 KiB fit every one of them. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}
ENTRY(Reset_Handler)
_min_stack = 4K;

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > FLASH
  .text : { *(.text*) *(.rodata*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  .init_array : {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH
  _sidata = LOADADDR(.data);
  /* *(.ramfunc*): functions marked PTP_HOT (ptp/placement.hpp) run from RAM, copied with .data */
  .data : { . = ALIGN(4); _sdata = .; *(.data*) *(.ramfunc*) . = ALIGN(4); _edata = .; } > RAM AT> FLASH
  .bss (NOLOAD) : { . = ALIGN(4); _sbss = .; *(.bss*) *(COMMON) . = ALIGN(4); _ebss = .; } > RAM
  _estack = ORIGIN(RAM) + LENGTH(RAM);
  ASSERT(_estack - _ebss >= _min_stack, "not enough RAM left for the stack")
}
