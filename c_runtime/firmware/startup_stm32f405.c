/* Start-up code of the STM32F405 (register level, no vendor files): the vector table (16 core
 * exceptions and the 82 peripheral interrupts of RM0090, table 61), the reset handler (FPU on,
 * .data copied, .bss zeroed, the stack painted, main()) and a fault handler that resets the core (a fault never
 * leaves the thrusters on a stale command: after reset the firmware outputs nothing until the
 * first state frame). Only SysTick and USART1 have handlers; the others reset too.
 */
#include <stdint.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack, _stack_limit;
extern int main(void);

void Reset_Handler(void);
void Default_Handler(void);
void SysTick_Handler(void);
void USART1_IRQHandler(void);

#define N_IRQ 82
#define UVAC_STACK_PAINT 0xA5A5A5A5u /* uvac_firmware.c counts the words not painted any more */
#define IRQ_USART1 37

typedef void (*handler)(void);

/* entries as addresses (uintptr_t): the first one is the stack top, not a function */
#define VECTOR(f) ((uintptr_t)(f))
__attribute__((section(".isr_vector"), used)) const uintptr_t uvac_vector_table[16 + N_IRQ] = {
    VECTOR(&_estack),          /* initial stack pointer */
    VECTOR(Reset_Handler),
    VECTOR(Default_Handler),   /* NMI */
    VECTOR(Default_Handler),   /* HardFault */
    VECTOR(Default_Handler),   /* MemManage */
    VECTOR(Default_Handler),   /* BusFault */
    VECTOR(Default_Handler),   /* UsageFault */
    0, 0, 0, 0,
    VECTOR(Default_Handler),   /* SVC */
    VECTOR(Default_Handler),   /* DebugMon */
    0,
    VECTOR(Default_Handler),   /* PendSV */
    VECTOR(SysTick_Handler),
    [16 + IRQ_USART1] = VECTOR(USART1_IRQHandler),
};

void Reset_Handler(void) {
  volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
  uint32_t *src, *dst;
  *cpacr |= (0xFu << 20); /* full access to CP10 and CP11: the FPU */
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  for (src = &_sidata, dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  {
    /* paint the stack below this frame, so that the firmware can report its high-water mark */
    uint32_t *sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    for (dst = &_stack_limit; dst < sp - 16;) *dst++ = UVAC_STACK_PAINT;
  }
  main();
  Default_Handler();
}

/* an unexpected exception or interrupt: reset the core (SCB AIRCR: VECTKEY | SYSRESETREQ) */
void Default_Handler(void) {
  volatile uint32_t *aircr = (volatile uint32_t *)0xE000ED0Cu;
  __asm__ volatile("dsb" ::: "memory");
  *aircr = (0x5FAu << 16) | (1u << 2);
  for (;;) __asm__ volatile("nop");
}
