// A log mapping file: which column (CSV) or variable (MATLAB .mat) of a foreign flight
// log holds which signal, in which unit and axis convention, so that a log loads without
// being edited.  Format (docs/identification.md, "Mapping files"):
//
//   name: trex550_hover_csv
//   format: csv                          # csv | mat; default from the log's extension
//   time: {column: t_s, unit: s}         # mat: {variable: t}
//   signals:
//     roll_rate: {column: y3_p, unit: rad/s, frame: frd}
//     v_east:    {column: y1_u, unit: m/s, frame: ned}
//     delta_lon: {column: d_lon, unit: "1", sign: -1}
//     mass:      {column: mass, unit: kg, optional: true}
//   input_interpolation: hold            # hold | cubic: how the inputs were applied (optional)
//   ignore: [y7_a_proxy, y8_b_proxy]     # columns deliberately not used (documentation)
//
// A PX4 ULog log (`format: ulog`, or a `.ulg` file) names topics and fields instead, and the
// topic whose time stamps are the log's time base; every other signal is interpolated onto
// them (flight_log_reader.h):
//
//   format: ulog
//   time: {topic: sensor_combined}               # field `timestamp` [us] unless `field:`
//   signals:
//     roll_rate: {topic: sensor_combined, field: "gyro_rad[0]", unit: rad/s}
//     roll:      {topic: vehicle_attitude, quaternion: q}   # q[0..3] -> Z-Y-X Euler angle
//     accel_x:   {topic: sensor_accel, instance: 1, field: x, unit: m/s^2}
//
// The SI value of a signal is  frame( sign * scale * unit(raw) + offset ): unit() converts
// to SI (deg -> rad, ft -> m, ...), and frame() converts the log's axis convention (FLU
// body axes, ENU, FLU/ENU Euler angles) to the project's FRD/NED one.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "identification/types.h"

namespace heli {
namespace ident {

struct SignalSource {
  std::string signal;              // known signal name (signals.h); "time" for the time stamps
  std::string column;              // CSV: column name; MAT: 1-based column number of `variable`
  std::string variable;            // MAT: variable name (struct fields as a.b); empty for CSV
  std::string topic;               // ULog: topic name; empty for CSV and MAT
  int instance = 0;                // ULog: the topic's multi_id
  std::string field;               // ULog: field ("gyro_rad[0]"); time: "timestamp" unless given
  std::string quaternion;          // ULog: field array q[0..3] (w, x, y, z body to NED) of roll/pitch/yaw
  std::string unit;                // unit of the raw values; empty: take the CSV header's unit
  std::optional<AxisFrame> frame;  // axis convention; none: the project's (FRD body, NED)
  double sign = 1.0;
  double scale = 1.0;
  double offset = 0.0;    // SI units, added after scaling
  bool optional = false;  // a missing column is then not an error
  bool held = false;      // a sensor's latest sample, held between samples: NaN (before the first) is accepted
  std::string where;      // "mapping.yaml:12:5", for error messages
};

struct LogMapping {
  std::string path;
  std::string name;
  std::string description;
  std::optional<LogFormat> format;  // none: from the log's extension
  SignalSource time;
  double sample_rate_hz = 0.0;  // resampling rate; 0: from the median time step
  // How the logged inputs were applied (hold: a simulator's or autopilot's commands); none:
  // detected from the log (input_interpolation.h).
  std::optional<InputInterpolation> input_interpolation;
  std::vector<SignalSource> signals;
  std::vector<std::string> ignored_columns;
};

// The conversion of a raw value of `source`, logged in `unit` (a known unit), to SI and the
// project's axes: frame( sign * scale * unit(raw) + offset ).
struct SiConversion {
  double factor = 1.0;  // of the unit
  double sign = 1.0;
  double scale = 1.0;
  double offset = 0.0;
  double frame_sign = 1.0;
  double frame_constant = 0.0;
  double operator()(double raw) const { return frame_sign * (sign * scale * factor * raw + offset) + frame_constant; }
};
SiConversion SourceToSi(const SignalSource& source, const std::string& unit);

// Loads and validates a mapping file; throws InputError naming the file, line, column and
// key (an unknown signal, unit or frame is an error that lists the known ones).
LogMapping LoadLogMapping(const std::string& path);

// The sign and the additive constant that convert a value in axis convention `frame` to
// the project's convention for `signal` (yaw in ENU: psi_NED = pi/2 - psi_ENU); throws
// InputError "<where>: ..." if the frame does not apply to the signal.
void FrameConversion(const std::string& signal, std::optional<AxisFrame> frame, const std::string& where, double* sign,
                     double* constant);

}  // namespace ident
}  // namespace heli
