/* ARM semihosting (the debugger's, here QEMU's -semihosting) without newlib's rdimon:
 * its stdio allocates buffers on the heap, which the firmware does not have. */
#ifndef HELI_FIRMWARE_MCU_SEMIHOSTING_H_
#define HELI_FIRMWARE_MCU_SEMIHOSTING_H_

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* SYS_WRITE0: a NUL-terminated string to the host's console. */
void heli_semihosting_write0(const char* text);
/* SYS_EXIT: ends the emulation, with exit status 0 for `status` 0 and 1 otherwise. */
void heli_semihosting_exit(int status) __attribute__((noreturn));

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* HELI_FIRMWARE_MCU_SEMIHOSTING_H_ */
