/* startup_cm4.c: the least a Cortex-M4F needs before main: the vector table (initial stack, reset)
 * and, in the reset handler, the FPU switched on (CP10/CP11 in CPACR) before any floating-point
 * instruction; then newlib's crt0 (_start, from --specs=rdimon.specs) zeroes .bss, opens the
 * semihosting console and calls main. For Arm's MPS2 AN386 board (QEMU: -M mps2-an386). */
#include <stdint.h>

extern void _start(void);
extern uint32_t __stack_top;

void Reset_Handler(void);
void Default_Handler(void);

void Default_Handler(void)
{
    for (;;) {
    }
}

__attribute__((section(".vectors"), used)) void (*const vectors[16])(void) = {
    (void (*)(void))&__stack_top, /* initial stack pointer */
    Reset_Handler,
    Default_Handler,              /* NMI */
    Default_Handler,              /* HardFault */
    Default_Handler,              /* MemManage */
    Default_Handler,              /* BusFault */
    Default_Handler,              /* UsageFault */
    0, 0, 0, 0,
    Default_Handler,              /* SVCall */
    Default_Handler,              /* DebugMonitor */
    0,
    Default_Handler,              /* PendSV */
    Default_Handler,              /* SysTick (polled here, not used as an interrupt) */
};

void Reset_Handler(void)
{
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20; /* CPACR: CP10, CP11 full access */
    __asm volatile("dsb\n\tisb");
    _start();
}
