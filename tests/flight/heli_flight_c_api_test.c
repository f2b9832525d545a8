/* The flight library's C interface (flight/c_api/heli_flight.h), used from C as an
 * autopilot would: every controller of the recorded trace (firmware/trace/heli_trace.h)
 * steps through it from caller storage with finite commands inside the limits; bad
 * configs and arguments give error codes, not crashes; a failure is sticky until reset;
 * the swashplate mix against hand-computed servo positions. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/trace/heli_trace.h"
#include "flight/c_api/heli_flight.h"

static int g_failures = 0;

#define CHECK(condition)                                                            \
  do {                                                                              \
    if (!(condition)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK(%s) failed\n", __FILE__, __LINE__, #condition); \
      ++g_failures;                                                                 \
    }                                                                               \
  } while (0)
#define CHECK_STATUS(expected, call)                                                                                   \
  do {                                                                                                                 \
    const heli_flight_status status_ = (call);                                                                         \
    if (status_ != (expected)) {                                                                                       \
      fprintf(stderr, "%s:%d: %s gave %s, expected %s\n", __FILE__, __LINE__, #call, heli_flight_status_name(status_), \
              heli_flight_status_name(expected));                                                                      \
      ++g_failures;                                                                                                    \
    }                                                                                                                  \
  } while (0)

static unsigned char g_storage[HELI_FLIGHT_STORAGE_BYTES];

/* Tick k's samples of the trace; the cursors advance through the sensors' arrays. */
typedef struct {
  int imu, gnss, baro, heading;
} Cursor;

static heli_flight_sensors Samples(int k, Cursor* cursor) {
  heli_flight_sensors s;
  memset(&s, 0, sizeof s);
  const double t = k * kHeliTracePeriod_s;
  s.valid = kHeliTraceValid[k];
  if (s.valid & HELI_FLIGHT_SAMPLE_IMU) {
    s.imu_time_s = t;
    memcpy(s.gyro_rad_s, kHeliTraceImu[cursor->imu].gyro_rad_s, sizeof s.gyro_rad_s);
    memcpy(s.accel_mps2, kHeliTraceImu[cursor->imu].accel_mps2, sizeof s.accel_mps2);
    ++cursor->imu;
  }
  if (s.valid & HELI_FLIGHT_SAMPLE_GNSS) {
    s.gnss_time_s = kHeliTraceGnss[cursor->gnss].time_s;
    memcpy(s.gnss_position_ned_m, kHeliTraceGnss[cursor->gnss].position_ned_m, sizeof s.gnss_position_ned_m);
    memcpy(s.gnss_velocity_ned_mps, kHeliTraceGnss[cursor->gnss].velocity_ned_mps, sizeof s.gnss_velocity_ned_mps);
    ++cursor->gnss;
  }
  if (s.valid & HELI_FLIGHT_SAMPLE_BARO) {
    s.baro_time_s = t;
    s.baro_altitude_m = kHeliTraceBaro[cursor->baro++];
  }
  if (s.valid & HELI_FLIGHT_SAMPLE_HEADING) {
    s.heading_time_s = t;
    s.heading_rad = kHeliTraceHeading[cursor->heading++];
  }
  return s;
}

static int InsideLimits(const heli_flight_commands* c, double limit) {
  const float* v = &c->lateral;
  for (int i = 0; i < 4; ++i) {
    if (!(isfinite(v[i]) && fabs(v[i]) <= limit)) return 0;
  }
  return 1;
}

static void TestReplay(int index) {
  heli_flight_config config;
  heli_trace_config(index, &config);
  CHECK(heli_flight_storage_bytes(&config) <= sizeof g_storage);
  heli_flight* flight = NULL;
  CHECK_STATUS(HELI_FLIGHT_OK, heli_flight_create_static(&config, g_storage, sizeof g_storage, &flight));
  if (flight == NULL) return;
  Cursor cursor = {0, 0, 0, 0};
  int bad = 0, rejected = 0;
  for (int k = 0; k < kHeliTraceTicks; ++k) {
    const heli_flight_sensors samples = Samples(k, &cursor);
    heli_flight_set_reference(flight, &kHeliTraceReference[k]);
    heli_flight_commands commands;
    const heli_flight_status status = heli_flight_step(flight, &samples, k * kHeliTracePeriod_s, &commands);
    if (status != HELI_FLIGHT_OK || !InsideLimits(&commands, config.input_limit)) ++bad;
    heli_flight_report report;
    heli_flight_read_report(flight, &report);
    if (report.health & HELI_FLIGHT_HEALTH_AIDING_REJECTED) ++rejected;
  }
  heli_flight_report report;
  CHECK_STATUS(HELI_FLIGHT_OK, heli_flight_read_report(flight, &report));
  printf(
      "%s: %d ticks, %d bad, %d with a measurement rejected; at the end position %.3f %.3f %.3f m, "
      "mass estimate %.3f kg\n",
      kHeliTraceConfigNames[index], kHeliTraceTicks, bad, rejected, report.position_ned_m[0], report.position_ned_m[1],
      report.position_ned_m[2], report.mass_estimate_kg);
  CHECK(bad == 0);
  CHECK(report.steps == (uint32_t)kHeliTraceTicks);
  /* The estimate stays near the trace's reference (the flight it records tracked it). */
  const heli_flight_reference* last = &kHeliTraceReference[kHeliTraceTicks - 1];
  for (int i = 0; i < 3; ++i) CHECK(fabs(report.position_ned_m[i] - last->position_ned_m[i]) < 3.0);
  if (config.controller == HELI_FLIGHT_CONTROLLER_BACKSTEPPING) {
    CHECK(report.mass_estimate_kg > config.backstepping.min_mass_estimate_kg);
  }
}

static heli_flight_status CreateWith(const heli_flight_config* config) {
  heli_flight* flight = NULL;
  const heli_flight_status status = heli_flight_create_static(config, g_storage, sizeof g_storage, &flight);
  if (status != HELI_FLIGHT_OK) CHECK(flight == NULL);
  return status;
}

static void TestBadConfigs(void) {
  heli_flight_config good;
  heli_trace_config(0, &good);
  CHECK_STATUS(HELI_FLIGHT_OK, CreateWith(&good));
  heli_flight_config c;
  heli_flight* flight = NULL;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_ARGUMENT,
               heli_flight_create_static(NULL, g_storage, sizeof g_storage, &flight));
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_ARGUMENT, heli_flight_create_static(&good, NULL, sizeof g_storage, &flight));
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_ARGUMENT, heli_flight_create_static(&good, g_storage, 100, &flight));
  c = good, c.control_period_s = -0.0025;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_CONFIG, CreateWith(&c));
  c = good, c.controller = (heli_flight_controller_kind)7;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_CONFIG, CreateWith(&c));
  c = good, c.precision = (heli_flight_precision)5;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_CONFIG, CreateWith(&c));
  c = good, c.input_limit = NAN;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_CONFIG, CreateWith(&c));
  c = good, c.ekf.history_length = HELI_FLIGHT_EKF_HISTORY + 1;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_CONFIG, CreateWith(&c));
  c = good, c.ekf.gnss_position_std_horizontal_m = 0.0;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_CONFIG, CreateWith(&c));
  c = good, c.initial.yaw_std_rad = 0.0;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_CONFIG, CreateWith(&c));
  c = good, c.backstepping.parameters[3] = INFINITY;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_CONFIG, CreateWith(&c));
  c = good, c.backstepping.min_mass_estimate_kg = 10.0, c.backstepping.max_mass_estimate_kg = 1.0;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_CONFIG, CreateWith(&c));
  c = good, c.controller_substeps = 0;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_CONFIG, CreateWith(&c));
  heli_trace_config(3, &c); /* the PID */
  c.pid.kp_z = NAN;
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_CONFIG, CreateWith(&c));
}

static void TestStepErrors(void) {
  heli_flight_config config;
  heli_trace_config(3, &config);
  heli_flight* flight = NULL;
  CHECK_STATUS(HELI_FLIGHT_OK, heli_flight_create_static(&config, g_storage, sizeof g_storage, &flight));
  if (flight == NULL) return;
  Cursor cursor = {0, 0, 0, 0};
  heli_flight_commands commands;
  heli_flight_sensors samples = Samples(0, &cursor);
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_ARGUMENT, heli_flight_step(NULL, &samples, 0.0, &commands));
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_ARGUMENT, heli_flight_step(flight, NULL, 0.0, &commands));
  /* No reference yet: the controller holds the estimate's position, and says so. */
  CHECK_STATUS(HELI_FLIGHT_OK, heli_flight_step(flight, &samples, 0.0, &commands));
  heli_flight_report report;
  heli_flight_read_report(flight, &report);
  CHECK((report.health & HELI_FLIGHT_HEALTH_NO_REFERENCE) != 0);
  /* Time must increase; the error is not sticky. */
  samples = Samples(1, &cursor);
  CHECK_STATUS(HELI_FLIGHT_ERROR_INVALID_ARGUMENT, heli_flight_step(flight, &samples, 0.0, &commands));
  CHECK_STATUS(HELI_FLIGHT_OK, heli_flight_step(flight, &samples, kHeliTracePeriod_s, &commands));
  CHECK(InsideLimits(&commands, config.input_limit));
  /* A non-finite IMU sample never reaches the filter: rejected, flagged, the last good one
   * held; the step succeeds with finite commands inside their limits. */
  samples = Samples(2, &cursor);
  samples.valid |= HELI_FLIGHT_SAMPLE_IMU;
  samples.imu_time_s = 2 * kHeliTracePeriod_s;
  samples.gyro_rad_s[1] = NAN;
  CHECK_STATUS(HELI_FLIGHT_OK, heli_flight_step(flight, &samples, 2 * kHeliTracePeriod_s, &commands));
  heli_flight_read_report(flight, &report);
  CHECK((report.health & HELI_FLIGHT_HEALTH_SENSOR_NOT_FINITE) != 0);
  CHECK(InsideLimits(&commands, config.input_limit));
  CHECK_STATUS(HELI_FLIGHT_OK, heli_flight_reset(flight));
  cursor.imu = cursor.gnss = cursor.baro = cursor.heading = 0;
  samples = Samples(0, &cursor);
  CHECK_STATUS(HELI_FLIGHT_OK, heli_flight_step(flight, &samples, 0.0, &commands));
  CHECK(InsideLimits(&commands, config.input_limit));
}

static void TestHeapAndDouble(void) {
  heli_flight_config config;
  heli_trace_config(0, &config);
  config.precision = HELI_FLIGHT_PRECISION_DOUBLE;
  CHECK(heli_flight_storage_bytes(&config) <= HELI_FLIGHT_STORAGE_BYTES_DOUBLE);
  heli_flight* flight = NULL;
  CHECK_STATUS(HELI_FLIGHT_OK, heli_flight_create(&config, &flight));
  if (flight == NULL) return;
  Cursor cursor = {0, 0, 0, 0};
  for (int k = 0; k < 400 && k < kHeliTraceTicks; ++k) {
    const heli_flight_sensors samples = Samples(k, &cursor);
    heli_flight_set_reference(flight, &kHeliTraceReference[k]);
    heli_flight_commands commands;
    CHECK_STATUS(HELI_FLIGHT_OK, heli_flight_step(flight, &samples, k * kHeliTracePeriod_s, &commands));
    CHECK(InsideLimits(&commands, config.input_limit));
  }
  heli_flight_destroy(flight);
}

static void TestSwashplate(void) {
  heli_flight_swashplate swash;
  heli_flight_h120_swashplate(&swash);
  float servos[4];
  heli_flight_commands c = {0.0f, 0.0f, 0.6f, -0.3f};
  CHECK(heli_flight_swashplate_mix(&swash, &c, servos) == 0);
  for (int i = 0; i < 3; ++i) CHECK(fabsf(servos[i] - 0.3f) < 1e-6f); /* collective: all three alike */
  CHECK(fabsf(servos[3] + 0.3f) < 1e-6f);
  /* Pitch up: the front servos rise by cos(60 deg) of the cyclic throw, the rear one falls. */
  c = (heli_flight_commands){0.0f, 1.0f, 0.0f, 0.0f};
  CHECK(heli_flight_swashplate_mix(&swash, &c, servos) == 0);
  CHECK(fabsf(servos[0] - 0.25f) < 1e-6f && fabsf(servos[1] - 0.25f) < 1e-6f && fabsf(servos[2] + 0.5f) < 1e-6f);
  /* Roll right: the left servo (-60 deg) rises, the right one falls, the rear one stays. */
  c = (heli_flight_commands){1.0f, 0.0f, 0.0f, 0.0f};
  CHECK(heli_flight_swashplate_mix(&swash, &c, servos) == 0);
  CHECK(fabsf(servos[0] - 0.4330127f) < 1e-6f && fabsf(servos[1] + 0.4330127f) < 1e-6f && fabsf(servos[2]) < 1e-6f);
  /* Full collective and full aft cyclic: the rear servo... and the clip is reported. */
  swash.collective_throw = 1.0;
  c = (heli_flight_commands){0.0f, -1.0f, 1.0f, 0.0f};
  CHECK(heli_flight_swashplate_mix(&swash, &c, servos) == 1);
  CHECK(servos[2] == 1.0f);
  swash.reverse[2] = 1;
  CHECK(heli_flight_swashplate_mix(&swash, &c, servos) == 1);
  CHECK(servos[2] == -1.0f);
  CHECK(heli_flight_swashplate_mix(NULL, &c, servos) == -1);
}

int main(void) {
  for (int i = 0; i < HELI_TRACE_NUM_CONFIGS; ++i) TestReplay(i);
  TestBadConfigs();
  TestStepErrors();
  TestHeapAndDouble();
  TestSwashplate();
  if (g_failures != 0) {
    fprintf(stderr, "%d checks failed\n", g_failures);
    return 1;
  }
  printf("heli_flight C interface: all checks passed\n");
  return 0;
}
