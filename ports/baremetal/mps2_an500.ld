/* Linker script for the QEMU mps2-an500 model (Cortex-M7): 4 MiB ZBT SSRAM at
 * 0x00000000 (code), 4 MiB at 0x20000000 (data, stack), 16 MiB PSRAM at
 * 0x60000000 (the static arena). .data is linked with LMA = VMA: QEMU's ELF
 * loader writes each section at its load address, so no copy is needed there;
 * the reset handler still copies when LMA != VMA (a flash target). */
ENTRY(skyray_reset_handler)

MEMORY
{
  CODE  (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
  PSRAM (rwx) : ORIGIN = 0x60000000, LENGTH = 16M
}

_stack_size = 64K;

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > CODE
  .text : { *(.text*) KEEP(*(.init)) KEEP(*(.fini)) *(.rodata*) . = ALIGN(8); } > CODE
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > CODE
  .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array*)) PROVIDE_HIDDEN(__preinit_array_end = .); } > CODE
  .init_array : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array*)) PROVIDE_HIDDEN(__init_array_end = .); } > CODE
  .fini_array : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array*)) PROVIDE_HIDDEN(__fini_array_end = .); } > CODE

  .data : { . = ALIGN(8); _sdata = .; *(.data*) . = ALIGN(8); _edata = .; } > RAM
  _sidata = LOADADDR(.data);
  .bss (NOLOAD) : { . = ALIGN(8); _sbss = .; __bss_start__ = .; *(.bss*) *(COMMON) . = ALIGN(8); _ebss = .; __bss_end__ = .; } > RAM
  .heap (NOLOAD) : { . = ALIGN(8); end = .; _end = .; __end__ = .; . += 256K; __HeapLimit = .; } > RAM
  .stack (NOLOAD) : { . = ALIGN(8); . += _stack_size; _estack = .; __stack = .; } > RAM
  .arena (NOLOAD) : { . = ALIGN(64); *(.skyray_arena*) } > PSRAM
}
