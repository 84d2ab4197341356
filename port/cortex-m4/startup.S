/*
 * startup.S - vector table and reset handler for a Cortex-M4F (QEMU
 * mps2-an386). Written in assembly so that nothing runs before the FPU is
 * enabled: the first instructions set CPACR.CP10/CP11 to full access
 * (bits 20-23 of 0xE000ED88), then DSB + ISB, then copy .data, clear .bss
 * and call main. main's return value goes to sc_m4_exit (semihosting exit
 * with that status). Faults go to sc_m4_fault (port_m4.c), which reports
 * and exits with status 3, so a crash under QEMU ends the run instead of
 * hanging it.
 */
    .syntax unified
    .cpu cortex-m4
    .fpu fpv4-sp-d16
    .thumb

    .section .vectors, "a", %progbits
    .global __vectors
__vectors:
    .word __stack_top__
    .word Reset_Handler
    .word NMI_Handler
    .word HardFault_Handler
    .word MemManage_Handler
    .word BusFault_Handler
    .word UsageFault_Handler
    .word 0, 0, 0, 0
    .word SVC_Handler
    .word DebugMon_Handler
    .word 0
    .word PendSV_Handler
    .word SysTick_Handler
    /* external interrupts are not used */

    .text
    .thumb_func
    .global Reset_Handler
    .type Reset_Handler, %function
Reset_Handler:
    /* 1. FPU: CP10 and CP11 full access */
    ldr r0, =0xE000ED88
    ldr r1, [r0]
    orr r1, r1, #(0xF << 20)
    str r1, [r0]
    dsb
    isb
    /* 2. .data from its load address */
    ldr r0, =__data_start__
    ldr r1, =__data_end__
    ldr r2, =__data_load__
1:  cmp r0, r1
    bhs 2f
    ldr r3, [r2], #4
    str r3, [r0], #4
    b 1b
    /* 3. .bss = 0 */
2:  ldr r0, =__bss_start__
    ldr r1, =__bss_end__
    movs r3, #0
3:  cmp r0, r1
    bhs 4f
    str r3, [r0], #4
    b 3b
    /* 4. main, then exit with its status */
4:  bl main
    bl sc_m4_exit
5:  b 5b
    .size Reset_Handler, . - Reset_Handler

    /* faults: r0 = the fault's name for sc_m4_fault(name, exception frame) */
    .macro FAULT name, str
    .thumb_func
    .weak \name
    .type \name, %function
\name:
    ldr r0, =\str
    tst lr, #4
    ite eq
    mrseq r1, msp
    mrsne r1, psp
    b sc_m4_fault
    .size \name, . - \name
    .endm

    FAULT NMI_Handler, s_nmi
    FAULT HardFault_Handler, s_hard
    FAULT MemManage_Handler, s_mem
    FAULT BusFault_Handler, s_bus
    FAULT UsageFault_Handler, s_usage
    FAULT SVC_Handler, s_svc
    FAULT DebugMon_Handler, s_dbg
    FAULT PendSV_Handler, s_pendsv

    .section .rodata.fault_names, "a", %progbits
s_nmi:    .asciz "NMI"
s_hard:   .asciz "HardFault"
s_mem:    .asciz "MemManage"
s_bus:    .asciz "BusFault"
s_usage:  .asciz "UsageFault"
s_svc:    .asciz "SVC"
s_dbg:    .asciz "DebugMon"
s_pendsv: .asciz "PendSV"
