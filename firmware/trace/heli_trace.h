/* A recorded flight for replay through the C interface (flight/c_api/heli_flight.h): the
 * sensor samples and the reference of each control tick, and the configs of the
 * controllers that fly it.  Written at build time by heli_trace_generator
 * (firmware/trace/trace_generator.cc) from a scenario the simulator flies; the same data
 * are built into the firmware image and into the host's replay (docs/flight.md). */
#ifndef HELI_FIRMWARE_TRACE_HELI_TRACE_H_
#define HELI_FIRMWARE_TRACE_HELI_TRACE_H_

#include <stdint.h>

#include "flight/c_api/heli_flight.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The firmware keeps the trace in its own memory region (mps2_an500.ld), apart from the
 * flash the flight software is measured in. */
#if defined(__arm__) && !defined(__linux__)
#define HELI_TRACE_DATA __attribute__((section(".heli_trace")))
#else
#define HELI_TRACE_DATA
#endif

typedef struct {
  float gyro_rad_s[3], accel_mps2[3];
} heli_trace_imu;
typedef struct {
  double time_s; /* of validity */
  float position_ned_m[3], velocity_ned_mps[3];
} heli_trace_gnss;

/* Tick k is at time k * kHeliTracePeriod_s; its IMU, baro and heading samples are valid
 * then.  kHeliTraceValid[k] says which samples tick k has (HELI_FLIGHT_SAMPLE_* bits);
 * each sensor's array holds its samples in tick order. */
extern const double kHeliTracePeriod_s;
extern const int kHeliTraceTicks;
extern const uint8_t kHeliTraceValid[];
extern const heli_trace_imu kHeliTraceImu[];
extern const float kHeliTraceBaro[];
extern const float kHeliTraceHeading[];
extern const heli_trace_gnss kHeliTraceGnss[];
extern const heli_flight_reference kHeliTraceReference[];

/* The controllers that replay it, in the order of their names. */
#define HELI_TRACE_NUM_CONFIGS 8
extern const char* const kHeliTraceConfigNames[HELI_TRACE_NUM_CONFIGS];
void heli_trace_config(int index, heli_flight_config* config);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* HELI_FIRMWARE_TRACE_HELI_TRACE_H_ */
