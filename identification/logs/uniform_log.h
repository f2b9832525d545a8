// Flight-log signals on a uniform time grid, and the preprocessing that identification
// owns: resampling from the log's own time stamps (never by sample count), marking gaps,
// selecting time windows, zero-phase low-pass filtering and trim removal.
#pragma once

#include <string>
#include <vector>

#include "identification/logs/flight_log_reader.h"

namespace heli {
namespace ident {

struct UniformLog {
  std::string path;
  double t0 = 0.0;  // time of sample 0 [s]
  double dt = 0.0;  // sample interval [s]
  int size = 0;
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  // values[signal][sample], SI
  std::vector<char> valid;                  // 0 for samples that fall into a gap of the original log

  double time(int k) const { return t0 + k * dt; }
  // The samples of signal `name`, or nullptr.
  const std::vector<double>* Find(const std::string& name) const;
  std::vector<double>* Find(const std::string& name);
};

struct ResampleOptions {
  double sample_rate_hz = 0.0;    // 0: the inverse of the median time step of the log
  double max_gap_s = 0.0;         // a longer step between stamps is a gap; 0: gap_median_steps
  double gap_median_steps = 5.0;  // ... median time steps of the log [1]
};

// The most memory one resampled log may take [bytes]: its values (8 bytes per sample and
// signal) and validity (1 byte per sample), and while it is made the interval and weight of
// each sample (16 bytes).  The pipeline holds at most kResampledLogCopies of it at once
// (identify: the prepared log, its copy with the trims removed, the fit's own arrays of
// outputs), so that with the raw log it stays below 2 GB; --sample-rate (or a mapping's
// sample_rate_hz, or a stray time stamp) beyond it is refused before anything is allocated.
constexpr double kMaxResampledLogBytes = 512.0 * (1 << 20);
constexpr int kResampledLogCopies = 3;

// The bytes Resample allocates for `samples` samples of `signals` signals.
double ResampledLogBytes(double samples, std::size_t signals);

// Linear interpolation of every signal onto t0, t0 + dt, ...; throws InputError on a
// non-positive rate or a grid of more than kMaxResampledLogBytes.
UniformLog Resample(const FlightLog& log, const ResampleOptions& options = {});

// A time window [begin_s, end_s] of the log.
struct TimeWindow {
  double begin_s = 0.0;
  double end_s = 0.0;
};

// Contiguous runs of valid samples inside the windows (all samples when `windows` is
// empty), as (first sample, number of samples).
std::vector<std::pair<int, int>> SelectRuns(const UniformLog& log, const std::vector<TimeWindow>& windows);

// Second-order Butterworth low-pass run forwards and backwards (zero phase, fourth-order
// magnitude), applied to each run separately; the ends are padded by odd reflection so
// that they start without a transient.  Throws InputError if the cutoff is not below the
// Nyquist frequency.
void ZeroPhaseLowPass(double dt, double cutoff_hz, std::vector<double>* values,
                      const std::vector<std::pair<int, int>>& runs);

// Subtracts the mean over each run from the named signals (trim removal for perturbation
// models).
void RemoveRunMeans(const std::vector<std::string>& names, const std::vector<std::pair<int, int>>& runs,
                    UniformLog* log);

}  // namespace ident
}  // namespace heli
