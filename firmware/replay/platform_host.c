/* The host's replay (firmware/CMakeLists.txt heli_replay_host): the firmware's replay
 * compiled for the host, printing to stdout, without a clock. */
#include <stdio.h>

#include "firmware/replay/replay_platform.h"

void heli_platform_print(const char* text) { fputs(text, stdout); }
uint32_t heli_platform_clock(void) { return 0; }
uint32_t heli_platform_calibration(void) { return 0; }
uint32_t heli_platform_stack_used(void) { return 0; }

int main(void) { return heli_replay(); }
