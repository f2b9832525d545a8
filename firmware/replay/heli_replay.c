/* The replay of the recorded trace (firmware/trace/heli_trace.h) through the C interface,
 * one pass per controller config: the same C99 source on the microcontroller (under QEMU)
 * and on the host, whose outputs firmware/compare_replay.py compares.
 *
 * Output lines (docs/flight.md, "The firmware image"):
 *   config <index> <name> <status of create> storage <bytes needed> of <bytes reserved>
 *   s <config> <tick> <status> <health> <4 commands> <position> <velocity> <euler>
 *       every float as the 8 hexadecimal digits of its IEEE bits, exact on both sides;
 *   timing <config> <phase> <count> <sum> <max>   clock ticks (the platform's counter) of
 *       the controller, the EKF prediction (IMU ticks without a fix), the prediction and
 *       GNSS update (fix ticks), the estimate's output stage, whole ticks with a prediction,
 *       all ticks;
 *   stack <bytes>, HELI_FIRMWARE_DONE.
 * The platform (replay_platform.h) prints a line, reads a counter and says how deep the
 * stack went. */
#include <stdint.h>
#include <string.h>

#include "firmware/replay/replay_platform.h"
#include "firmware/trace/heli_trace.h"
#include "flight/c_api/heli_flight.h"

/* The handle's storage: static, so that the link counts it in RAM. */
static unsigned char g_storage[HELI_FLIGHT_STORAGE_BYTES];

typedef struct {
  char text[256];
  int length;
} Line;

static void Put(Line* line, const char* text) {
  while (*text != '\0' && line->length < (int)sizeof(line->text) - 2) line->text[line->length++] = *text++;
  line->text[line->length] = '\0';
}

static void PutUnsigned(Line* line, uint32_t value) {
  char digits[11];
  int n = 0;
  do {
    digits[n++] = (char)('0' + value % 10u);
    value /= 10u;
  } while (value != 0u);
  char text[12];
  for (int i = 0; i < n; ++i) text[i] = digits[n - 1 - i];
  text[n] = '\0';
  Put(line, text);
}

static void PutHex(Line* line, float value) {
  uint32_t bits;
  memcpy(&bits, &value, sizeof bits);
  char text[10];
  text[0] = ' ';
  for (int i = 0; i < 8; ++i) text[1 + i] = "0123456789abcdef"[(bits >> (28 - 4 * i)) & 0xfu];
  text[9] = '\0';
  Put(line, text);
}

static void Emit(Line* line) {
  Put(line, "\n");
  heli_platform_print(line->text);
  line->length = 0;
  line->text[0] = '\0';
}

/* Clock ticks of one kind of step: count, sum, largest. */
typedef struct {
  const char* name;
  uint32_t count;
  uint64_t sum;
  uint32_t max;
} Phase;

static void Add(Phase* phase, uint32_t ticks) {
  ++phase->count;
  phase->sum += ticks;
  if (ticks > phase->max) phase->max = ticks;
}

static uint32_t Clock(void* context) {
  (void)context;
  return heli_platform_clock();
}

/* Replays the trace with config `index`; 0 if every step succeeded with finite commands. */
static int ReplayConfig(int index) {
  heli_flight_config config;
  heli_trace_config(index, &config);
  heli_flight* flight = NULL;
  const heli_flight_status created = heli_flight_create_static(&config, g_storage, sizeof g_storage, &flight);
  Line line = {{0}, 0};
  Put(&line, "config ");
  PutUnsigned(&line, (uint32_t)index);
  Put(&line, " ");
  Put(&line, kHeliTraceConfigNames[index]);
  Put(&line, " ");
  Put(&line, heli_flight_status_name(created));
  Put(&line, " storage ");
  PutUnsigned(&line, (uint32_t)heli_flight_storage_bytes(&config));
  Put(&line, " of ");
  PutUnsigned(&line, (uint32_t)sizeof g_storage);
  Emit(&line);
  if (created != HELI_FLIGHT_OK) return 1;
  heli_flight_set_clock(flight, Clock, NULL);

  /* The kinds of tick the budgets name. */
  Phase controller = {"controller", 0, 0, 0};
  Phase predict = {"ekf_predict", 0, 0, 0};           /* a tick with an IMU sample and no GNSS fix */
  Phase predict_gnss = {"ekf_predict_gnss", 0, 0, 0}; /* with a GNSS fix (replays the latency) */
  Phase estimate = {"estimate_output", 0, 0, 0};      /* output stage, rotor observer, estimate */
  Phase tick_predict = {"tick_controller_ekf_predict", 0, 0, 0};
  Phase tick_all = {"tick_all", 0, 0, 0};
  int failures = 0;
  int imu = 0, gnss = 0, baro = 0, heading = 0;
  for (int k = 0; k < kHeliTraceTicks; ++k) {
    const double time_s = k * kHeliTracePeriod_s;
    heli_flight_sensors samples;
    memset(&samples, 0, sizeof samples);
    samples.valid = kHeliTraceValid[k];
    if (samples.valid & HELI_FLIGHT_SAMPLE_IMU) {
      samples.imu_time_s = time_s;
      memcpy(samples.gyro_rad_s, kHeliTraceImu[imu].gyro_rad_s, sizeof samples.gyro_rad_s);
      memcpy(samples.accel_mps2, kHeliTraceImu[imu].accel_mps2, sizeof samples.accel_mps2);
      ++imu;
    }
    if (samples.valid & HELI_FLIGHT_SAMPLE_GNSS) {
      samples.gnss_time_s = kHeliTraceGnss[gnss].time_s;
      memcpy(samples.gnss_position_ned_m, kHeliTraceGnss[gnss].position_ned_m, sizeof samples.gnss_position_ned_m);
      memcpy(samples.gnss_velocity_ned_mps, kHeliTraceGnss[gnss].velocity_ned_mps,
             sizeof samples.gnss_velocity_ned_mps);
      ++gnss;
    }
    if (samples.valid & HELI_FLIGHT_SAMPLE_BARO) {
      samples.baro_time_s = time_s;
      samples.baro_altitude_m = kHeliTraceBaro[baro++];
    }
    if (samples.valid & HELI_FLIGHT_SAMPLE_HEADING) {
      samples.heading_time_s = time_s;
      samples.heading_rad = kHeliTraceHeading[heading++];
    }
    heli_flight_set_reference(flight, &kHeliTraceReference[k]);
    heli_flight_commands commands;
    const uint32_t start = heli_platform_clock();
    const heli_flight_status status = heli_flight_step(flight, &samples, time_s, &commands);
    const uint32_t ticks = heli_platform_clock() - start;
    heli_flight_report report;
    heli_flight_read_report(flight, &report);
    if (status == HELI_FLIGHT_OK) {
      heli_flight_timing timing;
      heli_flight_last_timing(flight, &timing);
      Add(&controller, timing.controller);
      Add(&estimate, timing.estimate);
      if (samples.valid & HELI_FLIGHT_SAMPLE_GNSS) {
        Add(&predict_gnss, timing.imu + timing.aiding);
      } else if (samples.valid & HELI_FLIGHT_SAMPLE_IMU) {
        Add(&predict, timing.imu);
        Add(&tick_predict, ticks);
      }
      Add(&tick_all, ticks);
    } else {
      ++failures;
    }
    const float* c = &commands.lateral;
    for (int i = 0; i < 4; ++i) {
      /* Finite and inside the limit, or the replay fails. */
      if (!(c[i] >= -(float)config.input_limit && c[i] <= (float)config.input_limit)) ++failures;
    }
    Put(&line, "s ");
    PutUnsigned(&line, (uint32_t)index);
    Put(&line, " ");
    PutUnsigned(&line, (uint32_t)k);
    Put(&line, " ");
    PutUnsigned(&line, (uint32_t)status);
    Put(&line, " ");
    PutUnsigned(&line, report.health);
    for (int i = 0; i < 4; ++i) PutHex(&line, c[i]);
    for (int i = 0; i < 3; ++i) PutHex(&line, report.position_ned_m[i]);
    for (int i = 0; i < 3; ++i) PutHex(&line, report.velocity_ned_mps[i]);
    for (int i = 0; i < 3; ++i) PutHex(&line, report.euler_rad[i]);
    Emit(&line);
  }
  const Phase* phases[] = {&controller, &predict, &predict_gnss, &estimate, &tick_predict, &tick_all};
  for (int p = 0; p < (int)(sizeof phases / sizeof phases[0]); ++p) {
    Put(&line, "timing ");
    Put(&line, kHeliTraceConfigNames[index]);
    Put(&line, " ");
    Put(&line, phases[p]->name);
    Put(&line, " ");
    PutUnsigned(&line, phases[p]->count);
    Put(&line, " ");
    PutUnsigned(&line, (uint32_t)phases[p]->sum);
    Put(&line, " ");
    PutUnsigned(&line, phases[p]->max);
    Emit(&line);
  }
  return failures;
}

int heli_replay(void) {
  int failures = 0;
  Line line = {{0}, 0};
  Put(&line, "calibration ");
  PutUnsigned(&line, heli_platform_calibration());
  Emit(&line);
  for (int i = 0; i < HELI_TRACE_NUM_CONFIGS; ++i) failures += ReplayConfig(i);
  Put(&line, "stack ");
  PutUnsigned(&line, heli_platform_stack_used());
  Emit(&line);
  Put(&line, failures == 0 ? "HELI_FIRMWARE_DONE" : "HELI_FIRMWARE_FAILED");
  Emit(&line);
  return failures == 0 ? 0 : 1;
}
