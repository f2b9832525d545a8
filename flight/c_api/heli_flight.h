/* The flight library's C interface for autopilots (docs/flight.md, "C interface").
 *
 * One handle runs what the flight computer runs every control period: the INS/GNSS EKF
 * with its output stage and rotor observer (flight/estimation/state_estimator.h), then a controller
 * (the PID or the adaptive backstepping controller, flight/control/controller_step.h) on the
 * estimate.  C99, usable from C and C++; implemented in C++ over the flight library
 * (flight/c_api/heli_flight.cc, compiled -fno-exceptions -fno-rtti).
 *
 *   heli_flight_config config;
 *   heli_flight_default_config(&config);          fill in gains, noise, initial estimate
 *   static unsigned char storage[HELI_FLIGHT_STORAGE_BYTES];
 *   heli_flight* flight;
 *   if (heli_flight_create_static(&config, storage, sizeof storage, &flight) != HELI_FLIGHT_OK) ...
 *   every control period:
 *     heli_flight_set_reference(flight, &reference);
 *     heli_flight_step(flight, &sensors, time_s, &commands);   commands -> mixer
 *
 * Memory: create_static places everything in the caller's buffer; nothing is allocated
 * then or later.  heli_flight_create (malloc once, host builds only) is left out when
 * HELI_FLIGHT_NO_HEAP is defined (the firmware build).  Errors are status codes, never
 * aborts; a failed step is sticky until heli_flight_reset.
 *
 * Units are SI, frames NED (inertial) and forward-right-down (body), angles Z-Y-X Euler.
 * Commands are the plant's normalised inputs in [-input_limit, input_limit]; docs/flight.md
 * maps them to a swashplate's servos (heli_flight_swashplate_mix below).
 */
#ifndef HELI_FLIGHT_C_API_HELI_FLIGHT_H_
#define HELI_FLIGHT_C_API_HELI_FLIGHT_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Sizes of the model vectors (generated/helicopter/model_info.h, generated/backstepping/
 * model_info.h; the adapter checks them at compile time). */
#define HELI_FLIGHT_NUM_INPUTS 4
#define HELI_FLIGHT_NUM_PLANT_PARAMETERS 38
#define HELI_FLIGHT_NUM_BACKSTEPPING_PARAMETERS 75
#define HELI_FLIGHT_NUM_ROTOR_STATES 5

/* IMU steps the EKF keeps for delayed GNSS fixes: 0.24 s at a 100 Hz IMU (the GNSS
 * latency must be shorter).  About 1.3 KiB of float each: most of the storage. */
#define HELI_FLIGHT_EKF_HISTORY 24

/* Bytes heli_flight_create_static needs for a float handle, any alignment (the adapter
 * checks it against the real size at compile time); a double handle needs
 * HELI_FLIGHT_STORAGE_BYTES_DOUBLE. */
#define HELI_FLIGHT_STORAGE_BYTES 40960u
#define HELI_FLIGHT_STORAGE_BYTES_DOUBLE 81920u

typedef enum {
  HELI_FLIGHT_OK = 0,
  HELI_FLIGHT_ERROR_INVALID_CONFIG = 1,        /* a setting out of range or making a law singular */
  HELI_FLIGHT_ERROR_INVALID_ARGUMENT = 2,      /* a null pointer, a buffer too small, time not increasing */
  HELI_FLIGHT_ERROR_INVALID_INPUT = 3,         /* a sample out of order (the estimator kept its state) */
  HELI_FLIGHT_ERROR_NOT_FINITE = 4,            /* a value computed is not finite: reset */
  HELI_FLIGHT_ERROR_INFLOW = 5,                /* the model's inflow solve failed: reset */
  HELI_FLIGHT_ERROR_NOT_POSITIVE_DEFINITE = 6, /* the EKF covariance failed: reset */
  HELI_FLIGHT_ERROR_NOT_INITIALIZED = 7,       /* used before creation */
  HELI_FLIGHT_ERROR_FAILED = 8                 /* an earlier step failed: reset before stepping again */
} heli_flight_status;

/* A name for logs ("ok", "invalid_config", ...). */
const char* heli_flight_status_name(heli_flight_status status);

/* Health bits (heli_flight_report.health): what the last step met without failing.  The
 * low bits are flight/status.h's HealthFlag values. */
#define HELI_FLIGHT_HEALTH_INFLOW_FAILED (1u << 0)
#define HELI_FLIGHT_HEALTH_OUTPUT_NOT_FINITE (1u << 1)
#define HELI_FLIGHT_HEALTH_INTERNAL_STATE_NOT_FINITE (1u << 2)
#define HELI_FLIGHT_HEALTH_AIDING_REJECTED (1u << 3) /* a measurement gated out, too old or out of order */
#define HELI_FLIGHT_HEALTH_ESTIMATOR_FAILED (1u << 4)
#define HELI_FLIGHT_HEALTH_SENSOR_NOT_FINITE (1u << 5) /* a non-finite sample rejected, the last good IMU held */
#define HELI_FLIGHT_HEALTH_IMU_GAP (1u << 6)           /* IMU samples missing: predicted over the gap */
#define HELI_FLIGHT_HEALTH_DEAD_RECKONING (1u << 7)    /* no GNSS fix accepted within the timeout */
#define HELI_FLIGHT_HEALTH_SATURATED (1u << 8)         /* a command is at its limit */
#define HELI_FLIGHT_HEALTH_NO_REFERENCE (1u << 9)      /* stepped without a reference: hold position */
#define HELI_FLIGHT_HEALTH_ESTIMATOR_RESET (1u << 10)  /* the divergence detector reset the filter */
#define HELI_FLIGHT_HEALTH_COMMAND_HELD (1u << 11)     /* a non-finite output: the last good command held */

typedef enum { HELI_FLIGHT_CONTROLLER_PID = 0, HELI_FLIGHT_CONTROLLER_BACKSTEPPING = 1 } heli_flight_controller_kind;
/* Where the backstepping controller takes the virtual controls' derivatives from. */
typedef enum { HELI_FLIGHT_DERIVATIVES_FILTER = 0, HELI_FLIGHT_DERIVATIVES_ANALYTIC = 1 } heli_flight_derivative_source;
typedef enum { HELI_FLIGHT_NETWORKS_LEAST_PARAMETER = 0, HELI_FLIGHT_NETWORKS_FULL_WEIGHTS = 1 } heli_flight_networks;
typedef enum { HELI_FLIGHT_MASS_LYAPUNOV = 0, HELI_FLIGHT_MASS_FORCE_BALANCE = 1 } heli_flight_mass_estimator;
typedef enum { HELI_FLIGHT_PRECISION_FLOAT = 0, HELI_FLIGHT_PRECISION_DOUBLE = 1 } heli_flight_precision;

/* flight/control/pid.h PidGains. */
typedef struct {
  double collective_trim;
  double kp_z, ki_z, kd_z;
  double kp_x, ki_x, kd_x;
  double k_pitch, k_pitch_rate;
  double kp_y, ki_y, kd_y;
  double k_roll, k_roll_rate;
  double kp_yaw, ki_yaw, kd_yaw;
} heli_flight_pid_gains;

/* flight/control/command_filter.h CommandFilterOptions (limits: INFINITY for none). */
typedef struct {
  double natural_frequency_rad_s, damping, magnitude_limit, rate_limit;
} heli_flight_command_filter;

/* flight/control/mass_estimator.h ForceBalanceOptions. */
typedef struct {
  double filter_time_constant_s, excitation_time_constant_s, excitation_threshold, forgetting_per_s, force_noise_n,
      adaptation_rate_per_s, wind_gain_per_s, initial_mass_std_kg, initial_wind_std_mps, max_mass_std_kg, gravity_mps2;
} heli_flight_force_balance;

/* flight/control/backstepping.h BacksteppingSettings (the design model is config.design_parameters). */
typedef struct {
  heli_flight_networks networks;
  heli_flight_derivative_source derivatives;
  heli_flight_mass_estimator mass_estimator;
  double parameters[HELI_FLIGHT_NUM_BACKSTEPPING_PARAMETERS]; /* gains + design model, bs::parameter order */
  double initial_mass_estimate_kg, min_mass_estimate_kg, max_mass_estimate_kg;
  double initial_gamma_hat[4], max_gamma_hat[4], weight_rate[4], weight_leakage[4];
  heli_flight_command_filter filter_v, filter_r, filter_psi;
  double air_density, rotor_radius, rotor_speed, thrust_gain_k1, collective_gain, collective_offset;
  heli_flight_force_balance force_balance;
  /* Velocity disturbance observer fed forward into the velocity law (0: the paper's law, 1: on). */
  int disturbance_compensation;
  double disturbance_observer_bandwidth_rad_s, disturbance_compensation_limit_mps2;
} heli_flight_backstepping_gains;

/* flight/estimation/ins_ekf.h InsEkfOptions (the history is HELI_FLIGHT_EKF_HISTORY) and the output
 * stage of flight/estimation/state_estimator.h. */
typedef struct {
  double gravity_mps2;
  double gyro_noise_density_rad_s_sqrt_hz, accel_noise_density_mps2_sqrt_hz;
  double gyro_bias_random_walk_rad_s2_sqrt_hz, accel_bias_random_walk_mps3_sqrt_hz, baro_bias_random_walk_m_sqrt_s;
  double gnss_position_std_horizontal_m, gnss_position_std_vertical_m;
  double gnss_velocity_std_horizontal_mps, gnss_velocity_std_vertical_mps;
  double baro_std_m, heading_std_rad;
  double initial_gyro_bias_std_rad_s, initial_accel_bias_std_mps2, initial_baro_bias_std_m;
  double gate_gnss_position, gate_gnss_velocity, gate_baro, gate_heading;
  int history_length; /* IMU steps used, 1 .. HELI_FLIGHT_EKF_HISTORY */
  double max_imu_interval_s;
  double output_time_constant_s; /* 0: no output stage */
  int observer_substeps;         /* RK4 steps of the rotor observer per period */
} heli_flight_ekf_options;

/* Where the EKF starts: the estimate and its standard deviations at time_s. */
typedef struct {
  double time_s;
  double position_ned_m[3], velocity_ned_mps[3], euler_rad[3];
  double position_std_m[3], velocity_std_mps[3], tilt_std_rad, yaw_std_rad;
  double rotor_states[HELI_FLIGHT_NUM_ROTOR_STATES]; /* where the rotor observer starts (report order) */
} heli_flight_initial_estimate;

typedef struct {
  heli_flight_controller_kind controller;
  heli_flight_precision precision;
  double control_period_s; /* between heli_flight_step calls */
  int controller_substeps; /* RK4 steps of the controller's internal states per period */
  double input_limit;      /* commands saturated to [-limit, limit] */
  heli_flight_pid_gains pid;
  heli_flight_backstepping_gains backstepping;
  /* What the controller and the rotor observer believe the helicopter is
   * (generated/helicopter/model_info.h parameter order). */
  double design_parameters[HELI_FLIGHT_NUM_PLANT_PARAMETERS];
  heli_flight_ekf_options ekf;
  heli_flight_initial_estimate initial;
} heli_flight_config;

/* The flight library's defaults (zero gains, the default noise and gates); a caller fills
 * in gains, design parameters and the initial estimate. */
void heli_flight_default_config(heli_flight_config* config);

/* The measurements that came in since the last step; `valid` says which (a bit set).
 * Times are times of validity [s] (a GNSS fix arrives after its latency). */
#define HELI_FLIGHT_SAMPLE_IMU (1u << 0)
#define HELI_FLIGHT_SAMPLE_GNSS (1u << 1)
#define HELI_FLIGHT_SAMPLE_BARO (1u << 2)
#define HELI_FLIGHT_SAMPLE_HEADING (1u << 3)
typedef struct {
  uint32_t valid;
  double imu_time_s;
  float gyro_rad_s[3]; /* body rates p, q, r */
  float accel_mps2[3]; /* specific force, body axes (about (0, 0, -g) level at rest) */
  double gnss_time_s;
  float gnss_position_ned_m[3], gnss_velocity_ned_mps[3];
  double baro_time_s;
  float baro_altitude_m; /* up positive */
  double heading_time_s;
  float heading_rad;
} heli_flight_sensors;

/* What to follow from time_s on: position and heading with their derivatives.  Between
 * samples the controller reads it as the Taylor polynomial of these derivatives. */
typedef struct {
  double time_s;
  float position_ned_m[3], velocity_ned_mps[3], acceleration_ned_mps2[3], jerk_ned_mps3[3], snap_ned_mps4[3];
  float yaw_rad, yaw_rate_rad_s, yaw_acceleration_rad_s2, yaw_jerk_rad_s3;
} heli_flight_reference;

/* The plant's normalised inputs, saturated to [-input_limit, input_limit]: lateral cyclic
 * (+ rolls right), longitudinal cyclic (+ pitches up), collective (+ raises thrust), pedal
 * (+ yaw rate to the right through the heading-hold gyro). */
typedef struct {
  float lateral, longitudinal, collective, pedal;
} heli_flight_commands;

/* The state of a handle after its last step. */
typedef struct {
  heli_flight_status status; /* of the last step */
  uint32_t health;           /* HELI_FLIGHT_HEALTH_* of the last step */
  uint32_t steps;            /* successful steps since create or reset */
  double time_s;             /* of the last step */
  float position_ned_m[3], velocity_ned_mps[3], euler_rad[3], body_rate_rad_s[3];
  float gyro_bias_rad_s[3], accel_bias_mps2[3], baro_bias_m;
  float rotor_states[HELI_FLIGHT_NUM_ROTOR_STATES]; /* flap lon, lat, flybar lon, lat, gyro integral */
  float mass_estimate_kg;                           /* backstepping; 0 for the PID */
} heli_flight_report;

typedef struct heli_flight heli_flight;

/* Bytes a handle with `config` needs (0 for an unknown precision). */
size_t heli_flight_storage_bytes(const heli_flight_config* config);
/* A handle in `storage` (any alignment, `bytes` at least heli_flight_storage_bytes);
 * HELI_FLIGHT_ERROR_INVALID_CONFIG for a config the laws cannot run with (no handle then). */
heli_flight_status heli_flight_create_static(const heli_flight_config* config, void* storage, size_t bytes,
                                             heli_flight** handle);
#ifndef HELI_FLIGHT_NO_HEAP
/* The same in memory allocated once here; heli_flight_destroy frees it. */
heli_flight_status heli_flight_create(const heli_flight_config* config, heli_flight** handle);
void heli_flight_destroy(heli_flight* handle);
#endif

/* Back to the state after creation (the estimator at config.initial, the controller's
 * internal states started again at the next step). */
heli_flight_status heli_flight_reset(heli_flight* handle);

/* The reference from reference->time_s on (kept until the next call). */
heli_flight_status heli_flight_set_reference(heli_flight* handle, const heli_flight_reference* reference);

/* One control period at time_s (increasing): the measurements through the estimator, then
 * the controller on the estimate.  `out` receives the commands; on a failure it holds the
 * last good ones (zero before any), and the handle fails every step until reset. */
heli_flight_status heli_flight_step(heli_flight* handle, const heli_flight_sensors* samples, double time_s,
                                    heli_flight_commands* out);

heli_flight_status heli_flight_read_report(const heli_flight* handle, heli_flight_report* report);

/* Profiling: a free-running counter the adapter reads around the phases of each step
 * (NULL: none).  The last step's counts, as differences of the counter (modulo 2^32). */
typedef uint32_t (*heli_flight_clock)(void* context);
void heli_flight_set_clock(heli_flight* handle, heli_flight_clock clock, void* context);
typedef struct {
  uint32_t imu;        /* the IMU sample: the EKF prediction */
  uint32_t aiding;     /* GNSS, baro and heading updates (a late fix re-runs the predictions since) */
  uint32_t estimate;   /* the output stage and the rotor observer */
  uint32_t controller; /* the controller's output and the advance of its internal states */
} heli_flight_timing;
void heli_flight_last_timing(const heli_flight* handle, heli_flight_timing* timing);

/* Swashplate mixing (docs/flight.md): the normalised commands to an H-120 (120 degree
 * CCPM) swashplate's three servos and the tail servo, each in [-1, 1] (servo i's PWM is
 * centre + out * half range).  `servo_angle_deg[3]`: the servos' positions around the
 * swashplate, measured from the front towards the right (H-120: 0, 120, 240... see
 * heli_flight_h120_swashplate); `collective_throw`, `cyclic_throw`: the fraction of
 * servo travel a full collective or cyclic command uses; `reverse[4]`: per servo (tail
 * last), 1 to reverse. */
typedef struct {
  double servo_angle_deg[3];
  double collective_throw, cyclic_throw;
  int reverse[4];
} heli_flight_swashplate;
/* ArduPilot's H3-120 layout: servos at -60 (front left), 60 (front right), 180 (rear). */
void heli_flight_h120_swashplate(heli_flight_swashplate* swashplate);
/* `servos[4]`: three swashplate servos, then the tail, clipped to [-1, 1].  Returns 1 if
 * any servo was clipped, 0 otherwise, -1 for a null argument. */
int heli_flight_swashplate_mix(const heli_flight_swashplate* swashplate, const heli_flight_commands* commands,
                               float servos[4]);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* HELI_FLIGHT_C_API_HELI_FLIGHT_H_ */
