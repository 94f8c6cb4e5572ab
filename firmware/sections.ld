/* SPDX-License-Identifier: Apache-2.0 */
/* Sections common to every kdtrav board. A board file defines MEMORY {FLASH, RAM} and
 * __stack_size, then INCLUDEs this file (the linker finds it through -L).
 *
 * Symbols for startup.c:
 *   _sidata             load address of .data in FLASH
 *   _sdata, _edata      .data in RAM
 *   _sbss, _ebss        .bss in RAM
 *   __stack_limit       lowest address of the stack reservation
 *   _estack             top of RAM, the initial stack pointer
 * There is no heap: nothing between .bss and the stack is handed out, and the image
 * is linked with malloc and friends wrapped to undefined symbols (firmware/CMakeLists.txt). */
ENTRY(Reset_Handler)

_estack = ORIGIN(RAM) + LENGTH(RAM);
__stack_limit = _estack - __stack_size;

SECTIONS
{
  .isr_vector :
  {
    . = ALIGN(4);
    KEEP(*(.isr_vector))
  } > FLASH

  .text :
  {
    . = ALIGN(4);
    *(.text .text.* .gnu.linkonce.t.*)
    *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
    . = ALIGN(4);
  } > FLASH

  .rodata :
  {
    . = ALIGN(4);
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(4);
  } > FLASH

  /* Unwind tables: libgcc's soft-float and division helpers may carry them even
   * though the image is built without exceptions. */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  /* Constructors (the test runner registers its tests from static constructors). */
  .preinit_array :
  {
    . = ALIGN(4);
    __preinit_array_start = .;
    KEEP(*(.preinit_array*))
    __preinit_array_end = .;
  } > FLASH
  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    __init_array_end = .;
  } > FLASH
  .fini_array :
  {
    . = ALIGN(4);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array*))
  } > FLASH

  _sidata = LOADADDR(.data);
  .data :
  {
    . = ALIGN(4);
    _sdata = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) :
  {
    . = ALIGN(8);
    _sbss = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(8);
    _ebss = .;
  } > RAM
  /* newlib's _sbrk would start a heap here; the image must never link one. */
  end = _ebss;

  ASSERT(_ebss <= __stack_limit, "RAM overflow: .data + .bss reach into the stack reservation")

  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}
