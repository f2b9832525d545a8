/* What the replay (heli_replay.c) needs of the machine it runs on: the microcontroller's
 * (firmware/mcu/platform_mcu.c: semihosting and SysTick) or the host's
 * (firmware/replay/platform_host.c: stdout, no clock). */
#ifndef HELI_FIRMWARE_REPLAY_REPLAY_PLATFORM_H_
#define HELI_FIRMWARE_REPLAY_REPLAY_PLATFORM_H_

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Writes a NUL-terminated line (with its newline). */
void heli_platform_print(const char* text);
/* A free-running up-counter (0 on the host): the replay's and the adapter's timing. */
uint32_t heli_platform_clock(void);
/* Counter ticks of a loop of HELI_PLATFORM_CALIBRATION_INSTRUCTIONS instructions. */
#define HELI_PLATFORM_CALIBRATION_INSTRUCTIONS 100000u
uint32_t heli_platform_calibration(void);
/* The deepest the stack has gone so far [bytes] (0 where unknown). */
uint32_t heli_platform_stack_used(void);

/* The replay: 0 when every config stepped through the trace with finite commands inside
 * their limits. */
int heli_replay(void);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* HELI_FIRMWARE_REPLAY_REPLAY_PLATFORM_H_ */
