/* STM32F405xG memory map (RM0090): 1 MB flash at 0x08000000 (the vector table at its start),
 * 112 + 16 KB contiguous SRAM1/SRAM2 at 0x20000000. The 64 KB CCM RAM at 0x10000000 is not used.
 * A smaller part of the family (F405xE: 512 KB flash) needs only FLASH's LENGTH changed. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

/* the stack grows down from the top of SRAM; _stack_limit is the lowest address it may reach */
_estack = ORIGIN(RAM) + LENGTH(RAM);
_stack_size = 8K;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : {
    *(.text*)
    *(.rodata*)
    . = ALIGN(4);
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  _sidata = LOADADDR(.data);
  .data : { _sdata = .; *(.data*) . = ALIGN(4); _edata = .; } > RAM AT > FLASH
  .bss (NOLOAD) : { _sbss = .; *(.bss*) *(COMMON) . = ALIGN(4); _ebss = .; } > RAM
  _stack_limit = _estack - _stack_size;
  ASSERT(_ebss <= _stack_limit, "RAM: .data + .bss overlap the stack")
}
