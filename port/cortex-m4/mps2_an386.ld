/*
 * mps2_an386.ld - memory map of QEMU's mps2-an386 (Cortex-M4F): 4 MiB of
 * code memory at 0x00000000, 4 MiB of RAM at 0x20000000. Read-only data and
 * the initial values of .data live in code memory; startup.S copies .data
 * and clears .bss. .storage is the emulated flash of port_m4.c (NOLOAD: it
 * keeps whatever it holds across a warm reset, like flash would; QEMU
 * starts it as zeros, port_m4 erases it at first use). No heap: nothing
 * here defines one, so a call to malloc or _sbrk fails to link.
 */
MEMORY
{
    CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

STACK_SIZE = DEFINED(STACK_SIZE) ? STACK_SIZE : 64K;
STORAGE_SIZE = DEFINED(STORAGE_SIZE) ? STORAGE_SIZE : 128K;

ENTRY(Reset_Handler)

SECTIONS
{
    .vectors : ALIGN(128)
    {
        KEEP(*(.vectors))
    } > CODE

    .text :
    {
        *(.text .text.*)
        *(.rodata .rodata.*)
        KEEP(*(.init))
        KEEP(*(.fini))
        . = ALIGN(4);
    } > CODE

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
    .ARM.exidx :
    {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > CODE

    .data : ALIGN(8)
    {
        __data_start__ = .;
        *(.data .data.*)
        . = ALIGN(8);
        __data_end__ = .;
    } > RAM AT > CODE
    __data_load__ = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(8)
    {
        __bss_start__ = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(8);
        __bss_end__ = .;
    } > RAM

    .storage (NOLOAD) : ALIGN(4096)
    {
        __storage_start__ = .;
        . += STORAGE_SIZE;
        __storage_end__ = .;
    } > RAM

    .stack (NOLOAD) : ALIGN(8)
    {
        __stack_limit__ = .;
        . += STACK_SIZE;
        __stack_top__ = .;
    } > RAM

    /DISCARD/ : { *(.note.GNU-stack) *(.comment) }
}
