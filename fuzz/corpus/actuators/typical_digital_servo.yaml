# Typical digital servos of a small (Raptor-90 / T-Rex 600-class) helicopter: three
# cyclic/collective servos and a tail servo.  Use in a scenario as
#   actuators: {preset: typical_digital_servo}
# (format: docs/scenarios.md, "Actuators").  These are class values for a generic
# installation, not the values of one servo: check them against the servos you fly.
#
# Source tags:
#   [C] catalogue class value of current high-speed digital heli servos (datasheet speed
#       at no load, 4.8-6 V); the conversion to the model's units is written out
#   [S] suggested plausible value, not from a datasheet (servo makers do not publish it)
#
# Conversions used below:
#   travel: the normalised input +-1 is taken as +-45 degrees of servo-arm rotation [S]
#     (a 1520 +- 500 us pulse on a servo of about 90 degrees total travel), so
#     rate limit [1/s] = (60 degrees / t_60) / 45 degrees;
#   bandwidth: for damping 0.7 the -3 dB bandwidth of the second-order servo equals its
#     natural frequency within 1 %, so w = 2 pi f;
#   delay: a digital servo reads a pulse when it ends and is sent one pulse per frame;
#     at a 333 Hz frame rate a new command waits half a frame on average (1.5 ms), plus
#     the pulse itself (1.52 ms centre pulse, 0.76 ms for narrow-pulse tail servos)
#     (frame rates and pulse widths: spartan-rc.com FAQ "frame rate and pulse width";
#     760 us at 333 Hz for the BLS251 / S9251 / S9256: helifreak.com thread t-81082).
name: typical_digital_servo
description: >-
  Class values for high-speed digital helicopter servos: cyclic/collective about
  0.08 s per 60 degrees and 8 Hz, tail about 0.06 s per 60 degrees and 12 Hz; 333 Hz
  frame rate.
actuators:
  delta_lat: &cyclic
    natural_frequency_rad_s: {value: 50.3, source: "[S] 8 Hz small-signal bandwidth, mid of the 6-12 Hz class of digital cyclic servos under light load: w = 2 pi 8 = 50.3 rad/s"}
    damping: {value: 0.7, source: "[S] well damped digital position loop (no published value); overshoot 4.6 %"}
    rate_limit_per_s: {value: 16.7, source: "[C] 0.08 s per 60 degrees (high-speed digital cyclic servos of the Futaba S9451 / BLS45x and Savox classes): 750 deg/s / 45 deg = 16.7 per second"}
    delay_s: {value: 0.003, source: "[S] 333 Hz frame: 1.5 ms mean wait + 1.52 ms pulse = 3.0 ms"}
  delta_lon: *cyclic
  delta_col: *cyclic
  # In this model delta_ped is the rate command into the AVCS heading-hold gyro, whose
  # loop (plant parameters) already holds the tail rotor's response; this block puts the
  # tail servo's lag and rate limit on that command, an approximation.
  delta_ped:
    natural_frequency_rad_s: {value: 75.4, source: "[S] 12 Hz, the top of the 6-12 Hz class (tail servos are the fastest): w = 2 pi 12 = 75.4 rad/s"}
    damping: {value: 0.7, source: "[S] as the cyclic servos"}
    rate_limit_per_s: {value: 22.2, source: "[C] 0.06 s per 60 degrees (digital tail servos of the Futaba BLS251 / S9257 class): 1000 deg/s / 45 deg = 22.2 per second"}
    delay_s: {value: 0.0023, source: "[S] 333 Hz frame, narrow (760 us) pulse: 1.5 ms mean wait + 0.76 ms pulse = 2.3 ms"}
