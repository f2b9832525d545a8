/* ARM semihosting calls (the "Semihosting for AArch32 and AArch64" specification): the
 * operation in r0, its argument in r1, BKPT 0xAB on M-profile cores. */
#include "firmware/mcu/semihosting.h"

#define SYS_WRITE0 0x04u
#define SYS_EXIT 0x18u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUN_TIME_ERROR 0x20023u

static uint32_t Call(uint32_t operation, const void* argument) {
  register uint32_t r0 __asm__("r0") = operation;
  register const void* r1 __asm__("r1") = argument;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void heli_semihosting_write0(const char* text) { Call(SYS_WRITE0, text); }

void heli_semihosting_exit(int status) {
  /* On AArch32 SYS_EXIT takes the reason itself: QEMU exits 0 for ApplicationExit and 1
   * for any other reason. */
  Call(SYS_EXIT, (const void*)(uintptr_t)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT : ADP_STOPPED_RUN_TIME_ERROR));
  for (;;) {
  }
}
