/* The replay's platform on the Cortex-M7 under QEMU (mps2-an500): semihosting for the
 * output and the exit, SysTick for the clock.
 *
 * SysTick runs from the core clock (CLKSOURCE = 1), 25 MHz on QEMU's mps2 boards; with
 * `-icount shift=0` one guest instruction is one virtual nanosecond, so one tick is 40
 * instructions.  It counts down from its 24-bit reload; SysTick_Handler counts the wraps,
 * so that heli_platform_clock() is a 32-bit up-counter.  QEMU does not implement the DWT
 * cycle counter (DWT_CYCCNT reads as zero there). */
#include <stdint.h>

#include "firmware/mcu/semihosting.h"
#include "firmware/replay/replay_platform.h"

#define SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t*)0xE000E018u)
#define SYST_RELOAD 0x00FFFFFFu

static volatile uint32_t g_systick_wraps = 0;

#ifdef HELI_FIRMWARE_PROFILE
/* A sampling profiler instead of the clock (HELI_FIRMWARE_PROFILE=ON in firmware/cross):
 * SysTick fires every HELI_PROFILE_PERIOD ticks and prints the interrupted PC, which
 * firmware/profile.sh attributes to functions. */
#define HELI_PROFILE_PERIOD 97u
void heli_profile_sample(const uint32_t* frame) {
  char text[16] = "pc ";
  const uint32_t pc = frame[6]; /* r0-r3, r12, lr, pc, xpsr */
  for (int i = 0; i < 8; ++i) text[3 + i] = "0123456789abcdef"[(pc >> (28 - 4 * i)) & 0xfu];
  text[11] = '\n';
  text[12] = '\0';
  heli_semihosting_write0(text);
}
__attribute__((naked)) void SysTick_Handler(void) {
  __asm__ volatile(
      "tst lr, #4\n"
      "ite eq\n"
      "mrseq r0, msp\n"
      "mrsne r0, psp\n"
      "b heli_profile_sample\n");
}
#define SYST_RELOAD_VALUE HELI_PROFILE_PERIOD
#else
void SysTick_Handler(void) { ++g_systick_wraps; }
#define SYST_RELOAD_VALUE SYST_RELOAD
#endif

void heli_platform_start_clock(void) {
  SYST_RVR = SYST_RELOAD_VALUE;
  SYST_CVR = 0;
  SYST_CSR = 0x7u; /* enable, interrupt on wrap, core clock */
}

uint32_t heli_platform_clock(void) {
  uint32_t wraps, value;
  do { /* a wrap between the two reads shows as a changed count: read again */
    wraps = g_systick_wraps;
    value = SYST_CVR;
  } while (wraps != g_systick_wraps);
  return (wraps << 24) + (SYST_RELOAD - value);
}

uint32_t heli_platform_calibration(void) {
  /* 2 instructions per iteration (subs, bne) plus the set-up. */
  uint32_t n = HELI_PLATFORM_CALIBRATION_INSTRUCTIONS / 2u;
  const uint32_t start = heli_platform_clock();
  __asm__ volatile(
      "1: subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+r"(n)
      :
      : "cc");
  return heli_platform_clock() - start;
}

void heli_platform_print(const char* text) { heli_semihosting_write0(text); }

/* The stack is painted at reset (startup.c); the lowest word no longer painted is how
 * deep it went. */
extern uint32_t __stack_limit__[];
extern uint32_t __stack_top__[];
#define HELI_STACK_PAINT 0xC5C5C5C5u
uint32_t heli_platform_stack_used(void) {
  const uint32_t* p = __stack_limit__;
  while (p < __stack_top__ && *p == HELI_STACK_PAINT) ++p;
  return (uint32_t)((const char*)__stack_top__ - (const char*)p);
}
