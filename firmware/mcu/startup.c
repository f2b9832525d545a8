/* Reset and exceptions of the firmware image (QEMU mps2-an500, Cortex-M7): its own vector
 * table and reset handler instead of newlib's start files, whose reset locks the core up
 * under QEMU ("Lockup: can't escalate 3 to HardFault").
 *
 * Reset: copy .data from flash, zero .bss, paint the stack (for the high-water mark),
 * enable the FPU (CPACR: CP10 and CP11 full access; before any floating-point instruction,
 * so this file is built without any), run the static constructors (__libc_init_array),
 * then main; its return value ends the emulation through semihosting. */
#include <stdint.h>

#include "firmware/mcu/semihosting.h"

extern uint32_t __data_load__[], __data_start__[], __data_end__[];
extern uint32_t __bss_start__[], __bss_end__[];
extern uint32_t __stack_limit__[], __stack_top__[];

void __libc_init_array(void);
int main(void);
void SysTick_Handler(void);
void Reset_Handler(void) __attribute__((noreturn));

#define SCB_CPACR (*(volatile uint32_t*)0xE000ED88u)
#define HELI_STACK_PAINT 0xC5C5C5C5u

static void Fault(const char* what) {
  heli_semihosting_write0(what);
  heli_semihosting_exit(1);
}
static void HardFault_Handler(void) { Fault("HARDFAULT\n"); }
static void MemManage_Handler(void) { Fault("MEMMANAGE FAULT\n"); }
static void BusFault_Handler(void) { Fault("BUS FAULT\n"); }
static void UsageFault_Handler(void) { Fault("USAGE FAULT\n"); }
static void Unexpected_Handler(void) { Fault("UNEXPECTED EXCEPTION\n"); }

/* Initial stack pointer, then the handlers of exceptions 1-15 (the replay needs no
 * external interrupts). */
__attribute__((section(".isr_vector"), used)) static void (*const g_vectors[16])(void) = {
    (void (*)(void))__stack_top__,
    Reset_Handler,
    Unexpected_Handler, /* NMI */
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0,
    0,
    0,
    0,
    Unexpected_Handler, /* SVCall */
    Unexpected_Handler, /* DebugMonitor */
    0,
    Unexpected_Handler, /* PendSV */
    SysTick_Handler,
};

void Reset_Handler(void) {
  const uint32_t* from = __data_load__;
  for (uint32_t* to = __data_start__; to < __data_end__;) *to++ = *from++;
  for (uint32_t* p = __bss_start__; p < __bss_end__;) *p++ = 0u;
  /* Paint the stack below the frame this function runs in (256 bytes of margin). */
  uint32_t* sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (uint32_t* p = __stack_limit__; p < sp - 64; ++p) *p = HELI_STACK_PAINT;
  SCB_CPACR |= (0xFu << 20);
  __asm__ volatile("dsb\n isb" ::: "memory");
  __libc_init_array();
  heli_semihosting_exit(main());
}

/* The C library's exit path: nothing to flush (no stdio). */
void _exit(int status) { heli_semihosting_exit(status); }

/* __libc_init_array calls _init, which the start files left out would provide. */
void _init(void) {}
void _fini(void) {}
