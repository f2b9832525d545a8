/* Swashplate mixing of the flight library's normalised commands (flight/c_api/heli_flight.h,
 * docs/flight.md "Commands to a swashplate").  Plain C: no flight-library API, so that an
 * autopilot can take it alone.
 *
 * Servo i at azimuth psi_i (from the nose, positive towards the right) moves by
 *   collective_throw * collective + cyclic_throw * (cos(psi_i) * longitudinal - sin(psi_i) * lateral)
 * the form of ArduPilot's AP_MotorsHeli_Swash (roll factor cos(psi + 90 deg), pitch factor
 * cos(psi)) and PX4's ActuatorEffectivenessHelicopter (pitch * cos - roll * sin) with no
 * phase angle: a positive longitudinal command raises the front of the swashplate (pitch
 * up), a positive lateral command raises its left side (roll right). */
#include <math.h>

#include "flight/c_api/heli_flight.h"

static float Clip(double value, int* clipped) {
  if (value > 1.0) {
    *clipped = 1;
    return 1.0f;
  }
  if (value < -1.0) {
    *clipped = 1;
    return -1.0f;
  }
  return (float)value;
}

void heli_flight_h120_swashplate(heli_flight_swashplate* swashplate) {
  if (swashplate == NULL) return;
  /* ArduPilot's H3_120 defaults: servo 1 left front, servo 2 right front, servo 3 rear. */
  swashplate->servo_angle_deg[0] = -60.0;
  swashplate->servo_angle_deg[1] = 60.0;
  swashplate->servo_angle_deg[2] = 180.0;
  /* Half the travel to each: full collective plus full cyclic reach the end stops together
   * only on the servo the cyclic moves most. */
  swashplate->collective_throw = 0.5;
  swashplate->cyclic_throw = 0.5;
  for (int i = 0; i < 4; ++i) swashplate->reverse[i] = 0;
}

int heli_flight_swashplate_mix(const heli_flight_swashplate* swashplate, const heli_flight_commands* commands,
                               float servos[4]) {
  if (swashplate == NULL || commands == NULL || servos == NULL) return -1;
  const double kDegToRad = 3.14159265358979323846 / 180.0;
  int clipped = 0;
  for (int i = 0; i < 3; ++i) {
    const double azimuth = swashplate->servo_angle_deg[i] * kDegToRad;
    const double collective = commands->collective, longitudinal = commands->longitudinal;
    const double lateral = commands->lateral;
    double position = swashplate->collective_throw * collective +
                      swashplate->cyclic_throw * (cos(azimuth) * longitudinal - sin(azimuth) * lateral);
    if (swashplate->reverse[i]) position = -position;
    servos[i] = Clip(position, &clipped);
  }
  servos[3] = Clip(swashplate->reverse[3] ? -(double)commands->pedal : (double)commands->pedal, &clipped);
  return clipped;
}
