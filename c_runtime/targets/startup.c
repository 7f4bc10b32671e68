/* Cortex-M startup for qemu's mps2-an386 (M4) and mps2-an500 (M7) boards, processor-in-the-loop.
 *
 * Vector table first in flash; the reset handler enables the FPU (CP10/CP11 in CPACR) before any
 * floating-point instruction, copies .data, zeroes .bss, opens the semihosting channel and calls
 * main(); faults report over semihosting and exit with a status, so a crash fails the test.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern int main(void);
extern void initialise_monitor_handles(void);
extern void __libc_init_array(void);

void Reset_Handler(void);
void Fault_Handler(void);

/* newlib's init array wants these when the C runtime's crt0 is not used */
void _init(void);
void _fini(void);
void _init(void) {}
void _fini(void) {}

/* entries as addresses (uintptr_t): the first one is the stack top, not a function */
#define VECTOR(f) ((uintptr_t)(f))
__attribute__((section(".isr_vector"), used)) const uintptr_t vector_table[16] = {
    VECTOR(&_estack), /* initial stack pointer */
    VECTOR(Reset_Handler),
    VECTOR(Fault_Handler), /* NMI */
    VECTOR(Fault_Handler), /* HardFault */
    VECTOR(Fault_Handler), /* MemManage */
    VECTOR(Fault_Handler), /* BusFault */
    VECTOR(Fault_Handler), /* UsageFault */
    0, 0, 0, 0,
    VECTOR(Fault_Handler), /* SVC */
    VECTOR(Fault_Handler), /* DebugMon */
    0,
    VECTOR(Fault_Handler), /* PendSV */
    VECTOR(Fault_Handler), /* SysTick (never enabled as an interrupt) */
};

void Reset_Handler(void) {
  volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
  uint32_t *src, *dst;
  *cpacr |= (0xFu << 20); /* full access to CP10 and CP11: the FPU */
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  for (src = &_sidata, dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  initialise_monitor_handles();
  __libc_init_array();
  exit(main());
}

void Fault_Handler(void) {
  printf("FAULT: the core took an exception\n");
  exit(99);
}
