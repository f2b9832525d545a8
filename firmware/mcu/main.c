/* The firmware image's main: the replay (firmware/replay/heli_replay.c) with the clock
 * started. */
#include "firmware/replay/replay_platform.h"

void heli_platform_start_clock(void);

int main(void) {
  heli_platform_start_clock();
  return heli_replay();
}
