#include "runtime/simulation/option_tables.h"

#include <cmath>
#include <limits>

#include "runtime/common/text.h"

namespace heli {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
// Longest transport delay [s].
constexpr double kMaxDelay_s = 10.0;
// Largest broken-loop gain at the plant input (20 dB).
constexpr double kMaxLoopGain = 10.0;
// Longest turbulence scale length [m] (Dryden's are at most 533 m at altitude).
constexpr double kMaxScaleLength_m = 1e4;
// Turbulence seeds are 31-bit, so that every seed is also a valid YAML integer everywhere.
constexpr double kMaxSeed = 2147483647.0;
// Positions and heights of references [m]: a small helicopter's flight fits in 1000 km.
constexpr double kMaxDistance_m = 1e6;
// Angles [rad]: headings are unwrapped, but no reference turns a million radians.
constexpr double kMaxAngle_rad = 1e6;
// Servos: faster than 10^4 rad/s, damped more than 100 or moving more than 10^4 ranges per
// second, no servo of a small helicopter is.
constexpr double kMaxServoFrequency_rad_s = 1e4;
constexpr double kMaxServoDamping = 100.0;
constexpr double kMaxServoRate_per_s = 1e4;
// Excitation: every size derived from input is bounded.
constexpr double kMaxTime_s = 86400.0;         // start and durations: one day
constexpr double kMaxFrequency_rad_s = 1.0e4;  // about 1.6 kHz
constexpr double kMaxPulse_s = 3600.0;         // one pulse of a 3211 or doublet
constexpr double kMaxPeriod_s = 3600.0;        // multisine period
constexpr double kMaxPeriods = 1000;           // multisine periods
constexpr double kMaxStartPeriods = 100.0;     // sweep periods at the start frequency
constexpr double kMaxRateConstant = 20.0;      // C1 of the exponential sweep

OptionRange Time() { return Between(0.0, kMaxDuration_s); }
OptionRange Position() { return Between(-kMaxDistance_m, kMaxDistance_m); }
OptionRange Angle() { return Between(-kMaxAngle_rad, kMaxAngle_rad); }
OptionRange Frequency() { return Above(0.0).AtMost(kMaxFrequency_rad_s); }

std::vector<std::pair<std::string, LegProfile>> LegProfiles() {
  return {{"minimum_jerk", LegProfile::kMinimumJerk}, {"minimum_snap", LegProfile::kMinimumSnap}};
}

}  // namespace

const OptionTable& SimulationOptionTable() {
  using O = SimulationOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "simulation",
      {
          Number(&O::control_period_s, "control_period_s", "s", Above(0.0),
                 "controller sample time (zero-order hold on its inputs)"),
          Integer(&O::plant_substeps, "plant_substeps", Between(1, 1000), "RK4 steps per control period"),
          Number(&O::input_limit, "input_limit", "", Above(0.0).AtMost(1.0), "inputs saturated to [-limit, limit]"),
          Number(&O::input_delay_s, "input_delay_s", "s", Between(0.0, kMaxDelay_s),
                 "transport delay between the controller and every actuator (exact), added to each channel's own"),
          Number(&O::loop_gain, "loop_gain", "", Above(0.0).AtMost(kMaxLoopGain),
                 "broken-loop gain at the plant input, for gain-margin tests (docs/simulator.md)"),
          Section(&O::flight, "flight", FlightOptionTable,
                  "the flight library's build the controller and the estimator run in (docs/flight.md)"),
      },
      {
          Check<O>("control_period_s", "at least 1e-4 s (10 kHz)",
                   [](const O& o) -> std::string {
                     if (o.control_period_s >= kMinControlPeriod_s) return "";
                     return FormatNumber(o.control_period_s) + " s is shorter than " +
                            FormatNumber(kMinControlPeriod_s) + " s (10 kHz): no flight controller runs this fast";
                   }),
          Check<O>("control_period_s", "at most 1e7 control steps over duration_s",
                   [](const O& o) -> std::string {
                     if (o.duration_s / o.control_period_s <= kMaxControlSteps) return "";
                     return "gives " + FormatNumber(o.duration_s / o.control_period_s) +
                            " control steps over duration_s; at most 1e7 (a longer period or a shorter run)";
                   }),
      });
  return table;
}

const OptionTable& FlightOptionTable() {
  using O = FlightOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "flight library",
      {
          Choice(&O::precision, "precision", EnumChoices(PrecisionNames(), StringToPrecision),
                 "double, or float: the float build of the controller and the estimator, sampled as on a flight "
                 "computer"),
          Flag(&O::sampled, "sampled",
               "the ideal loop's controller sampled as on a flight computer (always with an estimate or in float)"),
      });
  return table;
}

const OptionTable& EnvelopeOptionTable() {
  using O = EnvelopeLimits;
  static const OptionTable table = OptionTable::Of<O>(
      "divergence limits",
      {
          Number(&O::max_tilt_rad, "max_tilt_rad", "rad", Above(0.0).AtMost(0.5 * M_PI), "|roll|, |pitch|"),
          Number(&O::max_body_rate_rad_s, "max_body_rate_rad_s", "rad/s", Above(0.0), "|p|, |q|, |r|"),
          Number(&O::max_speed_mps, "max_speed_mps", "m/s", Above(0.0), "|v|"),
          Number(&O::max_position_error_m, "max_position_error_m", "m", Above(0.0), "|P - P_ref|"),
          Number(&O::max_flapping_rad, "max_flapping_rad", "rad", Above(0.0), "|a|, |b|, |c|, |d|"),
      });
  return table;
}

const OptionTable& MetricsOptionTable() {
  using O = SimulationOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "metrics window",
      {
          Number(&O::metrics_start_s, "window_start_s", "s", Time(), "start of the tracking metrics' window"),
          Number(&O::metrics_end_s, "window_end_s", "s", Time().OrInfinity("the end of the run"),
                 "end of the window, clipped to the run"),
      },
      {Check<O>("window_end_s", "not before window_start_s", [](const O& o) -> std::string {
        if (!(o.metrics_end_s < o.metrics_start_s)) return "";
        return "must be >= " + FormatNumber(o.metrics_start_s, 6) + " (window_start_s), got " +
               FormatNumber(o.metrics_end_s, 6);
      })});
  return table;
}

const OptionTable& MassChangeOptionTable() {
  using O = MassChange;
  static const OptionTable table = OptionTable::Of<O>(
      "mass change",
      {
          Custom("type", "", "`mass_change`", "the kind of event").Required(),
          Number(&O::time_s, "time_s", "s", Time(), "when the plant's mass changes").Required(),
          Number(&O::mass_kg, "mass_kg", "kg", Above(0.0).AtMost(1000.0), "the mass from then on (inertia unchanged)")
              .Required(),
      });
  return table;
}

const OptionTable& GustOptionTable() {
  using O = GustOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "gust",
      {
          Choice(&O::shape, "shape",
                 {{"step", GustOptions::Shape::kStep}, {"one_minus_cosine", GustOptions::Shape::kOneMinusCosine}},
                 "time profile")
              .Required(),
          Choice(&O::axes, "axes", {{"body", GustOptions::Axes::kBody}, {"ned", GustOptions::Axes::kNed}},
                 "body-axis gusts turn with the vehicle (the paper's)")
              .Required(),
          Number(&O::start_s, "start_s", "s", Time(), "when the gust starts").Required(),
          Number(&O::magnitude_mps, "magnitude", "m/s", Between(0.0, kMaxWind_mps),
                 "speed along each axis of direction (the paper's 9 m/s on body x, y, z: 9 with [1, 1, 1])")
              .Required(),
          Vector(&O::direction, "direction", "", AnyFinite(), "per-axis weights"),
          Number(&O::duration_s, "duration_s", "s", Time(),
                 "step: how long (0: to the end); one_minus_cosine: the full rise and fall"),
      },
      {Check<O>("duration_s", "one_minus_cosine needs duration_s > 0", [](const O& o) -> std::string {
        return o.shape == GustOptions::Shape::kOneMinusCosine && !(o.duration_s > 0.0)
                   ? "missing or 0: a one_minus_cosine gust needs duration_s > 0 (its rise and fall)"
                   : "";
      })});
  return table;
}

const OptionTable& TurbulenceOptionTable() {
  using O = TurbulenceOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "Dryden turbulence",
      {
          Integer(&O::seed, "seed", Between(0, kMaxSeed), "seed of the turbulence field").Required(),
          Number(&O::intensity_mps, "intensity_mps", "m/s", Between(0.0, kMaxWind_mps), "sigma of each component")
              .Required(),
          Number(&O::scale_length_m, "scale_length_m", "m", Above(0.0).AtMost(kMaxScaleLength_m),
                 "scale length L of the three components")
              .Required(),
          Number(&O::airspeed_mps, "airspeed_mps", "m/s", Above(0.0).AtMost(kMaxWind_mps),
                 "mean speed V through the frozen field")
              .Required(),
      });
  return table;
}

const OptionTable& WindOptionTable() {
  using O = WindOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "wind",
      {
          Vector(&O::steady_ned_mps, "steady_ned_mps", "m/s", AnyFinite(), "steady wind, NED axes"),
          Section(&O::gust, "gust", GustOptionTable, "a discrete gust").MarksPresent(&GustOptions::enabled),
          Section(&O::turbulence, "turbulence", TurbulenceOptionTable,
                  "Dryden turbulence in NED axes (MIL-F-8785C forms, frozen field)")
              .MarksPresent(&TurbulenceOptions::enabled),
      },
      {Check<O>("steady_ned_mps", "at most 100 m/s", [](const O& o) -> std::string {
        if (o.steady_ned_mps.norm() <= kMaxWind_mps) return "";
        return FormatNumber(o.steady_ned_mps.norm()) + " m/s: faster than " + FormatNumber(kMaxWind_mps) +
               " m/s, no small helicopter flies in it";
      })});
  return table;
}

const OptionTable& ActuatorChannelOptionTable() {
  using O = ActuatorChannelOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "actuator channel",
      {
          Number(&O::natural_frequency_rad_s, "natural_frequency_rad_s", "rad/s",
                 Above(0.0).AtMost(kMaxServoFrequency_rad_s).OrZero("no servo"),
                 "the servo's w; without it the channel has no servo"),
          Number(&O::damping, "damping", "", Above(0.0).AtMost(kMaxServoDamping).OrZero("no servo"),
                 "the servo's zeta (required with a servo)"),
          Number(&O::rate_limit_per_s, "rate_limit_per_s", "1/s",
                 Above(0.0).AtMost(kMaxServoRate_per_s).OrInfinity("none"),
                 "the servo's rate limit, normalised input units per second"),
          Number(&O::delay_s, "delay_s", "s", Between(0.0, kMaxDelay_s), "transport delay, with or without a servo"),
      },
      {
          Check<O>("damping", "a servo needs a damping > 0",
                   [](const O& o) -> std::string {
                     return o.has_servo() && !(o.damping > 0.0) ? "must be > 0 (a servo needs a damping)" : "";
                   }),
          Check<O>("natural_frequency_rad_s", "damping and rate_limit_per_s belong to a servo",
                   [](const O& o) -> std::string {
                     return !o.has_servo() && (o.damping != 0.0 || std::isfinite(o.rate_limit_per_s))
                                ? "damping and rate_limit_per_s need a servo (natural_frequency_rad_s > 0)"
                                : "";
                   }),
      });
  return table;
}

const OptionTable& ActuatorSectionTable() {
  using O = ActuatorOptions;
  static const OptionTable table = [] {
    std::vector<OptionField> fields = {
        Custom("preset", "", "text", "a shipped preset's name (params/actuators/) or a file, read first"),
        SectionAt<O>([](O& o) -> void* { return &o.channels[0]; }, "all", ActuatorChannelOptionTable,
                     "one block for all inputs, or ..."),
    };
    for (int i = 0; i < kNumInputs; ++i) {
      fields.push_back(SectionAt<O>([i](O& o) -> void* { return &o.channels[i]; }, plant::input::kInfo[i].name,
                                    ActuatorChannelOptionTable, "... blocks named by the inputs (not both)"));
    }
    return OptionTable::Of<O>("actuators", std::move(fields));
  }();
  return table;
}

const OptionTable& HoverReferenceTable() {
  using O = HoverReferenceOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "hover", {
                   Vector(&O::position_m, "position_m", "m", Position(), "NED position held").Required(),
                   Number(&O::yaw_rad, "yaw_rad", "rad", Angle(), "heading held"),
               });
  return table;
}

const OptionTable& SquareReferenceTable() {
  using O = SquareReference::Options;
  static const OptionTable table = OptionTable::Of<O>(
      "square",
      {
          Number(&O::side_m, "side_m", "m", Above(0.0).AtMost(kMaxDistance_m), "side of the square").Required(),
          Number(&O::altitude_m, "altitude_m", "m", Position(), "above the origin").Required(),
          Number(&O::start_s, "start_s", "s", Time(), "hover before the first leg"),
          Number(&O::leg_duration_s, "leg_duration_s", "s", Above(0.0).AtMost(kMaxDuration_s), "one rest-to-rest leg")
              .Required(),
          Number(&O::heading_blend_s, "heading_blend_s", "s", Time(),
                 "heading turns, blends of the leg profile centred on the corners"),
          Choice(&O::profile, "leg_profile", LegProfiles(), "legs and heading turns"),
      },
      {Check<O>("heading_blend_s", "shorter than the leg", [](const O& o) -> std::string {
        if (o.heading_blend_s <= 0.999 * o.leg_duration_s) return "";
        return "must be <= " + FormatNumber(0.999 * o.leg_duration_s, 6) + ", got " +
               FormatNumber(o.heading_blend_s, 6);
      })});
  return table;
}

const OptionTable& SpiralReferenceTable() {
  using O = SpiralReference::Options;
  O file_defaults;
  file_defaults.descent_rate_mps = 0.0;  // no descent unless given (the struct's 0.2 is simulation 2's)
  static const OptionTable table = OptionTable::WithFileDefaults<O>(
      "spiral", file_defaults,
      {
          Number(&O::radius_m, "radius_m", "m", Above(0.0).AtMost(kMaxDistance_m), "radius").Required(),
          Number(&O::period_s, "period_s", "s", Above(0.0).AtMost(kMaxDuration_s), "one revolution").Required(),
          Number(&O::start_altitude_m, "start_altitude_m", "m", Position(), "altitude at t = 0").Required(),
          Number(&O::descent_rate_mps, "descent_rate_mps", "m/s", Between(-1e3, 1e3), "descent rate"),
          Number(&O::yaw_rad, "yaw_rad", "rad", Angle(), "heading held"),
      });
  return table;
}

const OptionTable& FigureEightReferenceTable() {
  using O = FigureEightReference::Options;
  static const OptionTable table = OptionTable::Of<O>(
      "figure-eight",
      {
          Number(&O::length_m, "length_m", "m", Above(0.0).AtMost(kMaxDistance_m), "extent along the long axis")
              .Required(),
          Number(&O::width_m, "width_m", "m", Above(0.0).AtMost(kMaxDistance_m),
                 "extent across (default: length_m / 2, Gerono's own shape)"),
          Number(&O::altitude_m, "altitude_m", "m", Position(), "above the origin").Required(),
          Number(&O::axis_heading_rad, "axis_heading_rad", "rad", Angle(), "direction of the long axis, from north"),
          Custom("peak_speed_mps", "m/s", "number, > 0", "the pace: the peak speed, or period_s (one of them)"),
          Number(&O::period_s, "period_s", "s", Above(0.0).AtMost(kMaxDuration_s), "one lap at full phase rate"),
          Number(&O::start_s, "start_s", "s", Time(), "hover at the crossing point before the ramp"),
          Number(&O::ramp_s, "ramp_s", "s", Above(0.0).AtMost(kMaxDuration_s),
                 "ramp-in of the phase rate (default: period_s)"),
      });
  return table;
}

const OptionTable& WaypointsReferenceTable() {
  using O = WaypointsReferenceOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "waypoints",
      {
          Custom("points", "", "list", "the waypoints, each {time_s, position_m, yaw_rad}").Required(),
          Choice(&O::profile, "leg_profile", LegProfiles(), "rest-to-rest legs between the waypoints"),
          Flag(&O::through, "through", "flown through on one minimum-snap path instead of stopped at"),
      },
      {Check<O>("leg_profile", "only for rest-to-rest legs", [](const O& o) -> std::string {
        return o.through && o.profile != LegProfile::kMinimumJerk
                   ? "applies to rest-to-rest legs; waypoints flown through (through: true) follow one minimum-snap "
                     "path"
                   : "";
      })});
  return table;
}

const OptionTable& WaypointTable() {
  using O = WaypointReference::Waypoint;
  static const OptionTable table =
      OptionTable::Of<O>("waypoint", {
                                         Number(&O::time_s, "time_s", "s", Between(-kMaxDuration_s, kMaxDuration_s),
                                                "when the waypoint is reached (later than the previous one's)")
                                             .Required(),
                                         Vector(&O::position, "position_m", "m", Position(), "NED position").Required(),
                                         Number(&O::yaw, "yaw_rad", "rad", Angle(), "heading"),
                                     });
  return table;
}

const OptionTable& CsvReferenceTable() {
  using O = CsvReferenceOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "CSV samples",
      {Text(&O::file, "file", "samples in a CSV file, relative to the scenario (docs/scenarios.md)").Required()});
  return table;
}

const OptionTable& SweepTable() {
  using O = FrequencySweep;
  static const OptionTable table = OptionTable::Of<O>(
      "frequency sweep",
      {
          Custom("type", "", "`sweep`", "an exponential frequency sweep").Required(),
          Number(&O::start_s, "start_s", "s", Between(0.0, kMaxTime_s), "start").Required(),
          Number(&O::duration_s, "duration_s", "s", Above(0.0).AtMost(kMaxTime_s), "total, start periods included")
              .Required(),
          Number(&O::start_frequency_rad_s, "start_frequency_rad_s", "rad/s", Frequency(), "start frequency")
              .AlsoAs("start_frequency_hz", "Hz", kTwoPi)
              .Required(),
          Number(&O::end_frequency_rad_s, "end_frequency_rad_s", "rad/s", Frequency(), "end frequency")
              .AlsoAs("end_frequency_hz", "Hz", kTwoPi)
              .Required(),
          Number(&O::amplitude, "amplitude", "", Above(0.0).AtMost(1.0), "peak, normalised input").Required(),
          Number(&O::fade_in_s, "fade_in_s", "s", Between(0.0, kMaxTime_s), "raised-cosine fade-in"),
          Number(&O::fade_out_s, "fade_out_s", "s", Between(0.0, kMaxTime_s), "raised-cosine fade-out"),
          Number(&O::start_periods, "start_periods", "", Between(0.0, kMaxStartPeriods),
                 "periods of the start frequency before the exponential part"),
          Number(&O::rate_constant, "rate_constant", "", Above(0.0).AtMost(kMaxRateConstant),
                 "C1 of the exponential law"),
      },
      {
          Check<O>("end_frequency_rad_s", "above the start frequency",
                   [](const O& o) -> std::string {
                     if (o.end_frequency_rad_s > o.start_frequency_rad_s) return "";
                     return "must be above the start frequency (" + FormatNumber(o.start_frequency_rad_s / kTwoPi) +
                            " Hz, got " + FormatNumber(o.end_frequency_rad_s / kTwoPi) + " Hz)";
                   }),
          Check<O>("fade_in_s", "at most half the duration",
                   [](const O& o) -> std::string {
                     if (!(o.fade_in_s > 0.5 * o.duration_s)) return "";
                     return FormatNumber(o.fade_in_s) + " s is longer than half the duration (duration_s " +
                            FormatNumber(o.duration_s) + " s): the fades would overlap";
                   }),
          Check<O>("fade_out_s", "at most half the duration",
                   [](const O& o) -> std::string {
                     if (!(o.fade_out_s > 0.5 * o.duration_s)) return "";
                     return FormatNumber(o.fade_out_s) + " s is longer than half the duration (duration_s " +
                            FormatNumber(o.duration_s) + " s): the fades would overlap";
                   }),
          Check<O>("start_periods", "leave time to sweep",
                   [](const O& o) -> std::string {
                     if (o.exponential_s() > 0.0) return "";
                     return FormatNumber(o.start_periods) + " periods of the start frequency last " +
                            FormatNumber(o.dwell_s()) + " s, not less than duration_s (" + FormatNumber(o.duration_s) +
                            " s): no time left to sweep";
                   }),
      });
  return table;
}

const OptionTable& PulsesTable() {
  using O = PulseSequence;
  static const OptionTable table = OptionTable::Of<O>(
      "3211 or doublet",
      {
          Custom("type", "", "`3211`, `doublet`", "+A 3, -A 2, +A 1, -A 1 pulses; or +A 1, -A 1").Required(),
          Number(&O::start_s, "start_s", "s", Between(0.0, kMaxTime_s), "start").Required(),
          Number(&O::pulse_s, "pulse_s", "s", Above(0.0).AtMost(kMaxPulse_s), "unit pulse width").Required(),
          Number(&O::amplitude, "amplitude", "", Between(-1.0, 1.0), "the first pulse's, non-zero").Required(),
      },
      {Check<O>("amplitude", "not 0",
                [](const O& o) -> std::string { return o.amplitude == 0.0 ? "must not be 0 (in [-1, 1])" : ""; })});
  return table;
}

const OptionTable& MultisineAmplitudeTable() {
  using O = MultisineDesign;
  static const OptionTable table = [] {
    std::vector<OptionField> fields;
    for (int i = 0; i < kNumInputs; ++i) {
      fields.push_back(NumberAt<O>([i](O& d) -> double& { return d.amplitude[i]; }, plant::input::kInfo[i].name, "",
                                   Above(0.0).AtMost(1.0).OrZero("not in the design"), "peak of this input"));
    }
    return OptionTable::Of<O>("multisine amplitudes", std::move(fields));
  }();
  return table;
}

const OptionTable& MultisineTable() {
  using O = MultisineDesign;
  static const OptionTable table = OptionTable::Of<O>(
      "multisine",
      {
          Number(&O::start_s, "start_s", "s", Between(0.0, kMaxTime_s), "start").Required(),
          Number(&O::period_s, "period_s", "s", Above(0.0).AtMost(kMaxPeriod_s), "period T (harmonics k / T)")
              .Required(),
          Integer(&O::periods, "periods", Between(1, kMaxPeriods), "periods flown"),
          Number(&O::min_frequency_rad_s, "min_frequency_rad_s", "rad/s", Frequency(), "band of the harmonics")
              .AlsoAs("min_frequency_hz", "Hz", kTwoPi)
              .Required(),
          Number(&O::max_frequency_rad_s, "max_frequency_rad_s", "rad/s", Frequency(), "band of the harmonics")
              .AlsoAs("max_frequency_hz", "Hz", kTwoPi)
              .Required(),
          Group<O>("amplitude", MultisineAmplitudeTable, "peak per input; inputs not named are not in the design"),
      },
      {
          Check<O>("periods", "at most one day",
                   [](const O& o) -> std::string {
                     if (!(o.periods * o.period_s > kMaxTime_s)) return "";
                     return std::to_string(o.periods) + " periods of " + FormatNumber(o.period_s) +
                            " s last more than one day";
                   }),
          Check<O>("max_frequency_rad_s", "above the minimum frequency",
                   [](const O& o) -> std::string {
                     return o.max_frequency_rad_s > o.min_frequency_rad_s ? "" : "must be above the minimum frequency";
                   }),
      });
  return table;
}

const OptionTable& ExcitationOptionTable() {
  using O = ExcitationOptions;
  static const OptionTable table = [] {
    std::vector<OptionField> fields = {
        Choice(&O::mode, "mode",
               {{"closed_loop", ExcitationMode::kClosedLoop}, {"open_loop", ExcitationMode::kOpenLoop}},
               "added to the controller's output, or the controller disconnected (trim input plus the excitation)"),
    };
    for (int i = 0; i < kNumInputs; ++i) {
      fields.push_back(
          Custom(plant::input::kInfo[i].name, "", "list", "signals on this input: sweeps, 3211s, doublets"));
    }
    fields.push_back(Custom("multisines", "", "list", "multisine designs over several inputs"));
    return OptionTable::Of<O>("excitation", std::move(fields));
  }();
  return table;
}

void ValidateSimulationOptions(const SimulationOptions& options) {
  ValidateOptions(SimulationOptionTable(), options, "simulation");
  ValidateOptions(EnvelopeOptionTable(), options.envelope, "envelope");
  ValidateOptions(MetricsOptionTable(), options, "metrics");
  for (int i = 0; i < kNumInputs; ++i) {
    ValidateOptions(ActuatorChannelOptionTable(), options.actuators.channels[i],
                    std::string("actuators.") + plant::input::kInfo[i].name);
  }
}

}  // namespace heli
