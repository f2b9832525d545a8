#include "identification/logs/uniform_log.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"

namespace heli {
namespace ident {
namespace {

// A rate from the median step within kRateSnapTolerance (relative) of a multiple of
// 1 / kRateSnapsPerHz Hz (a micro-hertz) is snapped to it: time stamps printed in decimal
// make 1/step a hair off a round rate (99.99999999998 Hz), and the grid should fall on the
// logged stamps.
constexpr double kRateSnapsPerHz = 1e6;
constexpr double kRateSnapTolerance = 1e-9;
// Slack of comparisons of times with the grid (rounding of t0 + k dt) [s] or [samples].
constexpr double kGridSlack = 1e-9;
// The low-pass filter's start-up transient decays within a few periods of its cutoff: the
// ends of a run are padded with this many cutoff periods [1].
constexpr double kPadCutoffPeriods = 3.0;
// Bounds on the resampled grid, checked before anything is allocated: at most this many
// samples, and at most this many per time stamp of the log (a stray stamp far after the
// others would otherwise make the grid span it: 1e6 s at 100 Hz is 1e8 samples).
constexpr double kMaxResampledSamples = 2.0e7;
constexpr double kMaxSamplesPerStamp = 1000.0;

// The largest step between two stamps, for the message about a grid too large.
std::string LargestStep(const std::vector<double>& t) {
  size_t worst = 1;
  for (size_t i = 1; i < t.size(); ++i) {
    if (t[i] - t[i - 1] > t[worst] - t[worst - 1]) worst = i;
  }
  std::ostringstream s;
  s << "the largest step is between samples " << worst << " and " << worst + 1 << " (time " << t[worst - 1] << " s to "
    << t[worst] << " s)";
  return s.str();
}

}  // namespace

const std::vector<double>* UniformLog::Find(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return &values[i];
  }
  return nullptr;
}

std::vector<double>* UniformLog::Find(const std::string& name) {
  return const_cast<std::vector<double>*>(static_cast<const UniformLog*>(this)->Find(name));
}

double ResampledLogBytes(double samples, std::size_t signals) {
  return samples * (8.0 * static_cast<double>(signals) + 1.0 + 16.0);
}

UniformLog Resample(const FlightLog& log, const ResampleOptions& options) {
  const std::vector<double>& t = log.time;
  std::vector<double> steps(t.size() - 1);
  for (size_t i = 1; i < t.size(); ++i) steps[i - 1] = t[i] - t[i - 1];
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double median_step = steps[steps.size() / 2];

  double rate = options.sample_rate_hz;
  if (rate == 0.0) {
    rate = 1.0 / median_step;
    const double round_rate = std::round(rate * kRateSnapsPerHz) / kRateSnapsPerHz;
    if (std::abs(round_rate - rate) <= kRateSnapTolerance * rate) rate = round_rate;
  }
  if (!(rate > 0.0) || !std::isfinite(rate)) {
    throw InputError(log.path + ": resampling rate " + FormatNumber(rate) +
                     " Hz (--sample-rate, or the mapping's sample_rate_hz): must be a finite number > 0");
  }
  const double max_gap = options.max_gap_s > 0.0 ? options.max_gap_s : options.gap_median_steps * median_step;

  UniformLog out;
  out.path = log.path;
  out.t0 = t.front();
  out.dt = 1.0 / rate;
  const double grid_size = std::floor((t.back() - t.front()) / out.dt + kGridSlack) + 1.0;
  if (!(grid_size <= kMaxResampledSamples && grid_size <= kMaxSamplesPerStamp * static_cast<double>(t.size()))) {
    std::ostringstream s;
    s << log.path << ": resampling " << t.back() - t.front() << " s at " << rate << " Hz would make " << grid_size
      << " samples from " << t.size() << " time stamps (at most " << kMaxResampledSamples << ", and "
      << kMaxSamplesPerStamp << " per stamp); " << LargestStep(t)
      << ": a stray time stamp, or a sample rate too high for this log?";
    throw InputError(s.str());
  }
  const double bytes = ResampledLogBytes(grid_size, log.signals.size());
  if (!(bytes <= kMaxResampledLogBytes)) {
    std::ostringstream s;
    s << log.path << ": resampling " << t.back() - t.front() << " s at " << rate << " Hz (--sample-rate, or the "
      << "mapping's sample_rate_hz) would make " << grid_size << " samples of " << log.signals.size()
      << " signals: " << FormatNumber(bytes / (1 << 20), 4) << " MiB, held up to " << kResampledLogCopies
      << " times; at most " << kMaxResampledLogBytes / (1 << 20) << " MiB (" << kResampledLogCopies
      << " copies within 2 GB): a lower --sample-rate, or a shorter log";
    throw InputError(s.str());
  }
  out.size = static_cast<int>(grid_size);
  out.valid.assign(out.size, 1);
  // Interval of the original stamps that holds each grid time, and its weight.
  std::vector<size_t> interval(out.size);
  std::vector<double> weight(out.size);
  size_t i = 0;
  for (int k = 0; k < out.size; ++k) {
    const double tk = out.time(k);
    while (i + 2 < t.size() && t[i + 1] <= tk) ++i;
    interval[k] = i;
    const double span = t[i + 1] - t[i];
    weight[k] = std::clamp((tk - t[i]) / span, 0.0, 1.0);
    if (span > max_gap && weight[k] > 0.0 && weight[k] < 1.0) out.valid[k] = 0;
  }
  for (const LogSignal& signal : log.signals) {
    std::vector<double> values(out.size);
    for (int k = 0; k < out.size; ++k) {
      const size_t j = interval[k];
      const double w = weight[k];
      values[k] = w == 0.0 ? signal.values[j] : (1.0 - w) * signal.values[j] + w * signal.values[j + 1];
    }
    out.names.push_back(signal.name);
    out.values.push_back(std::move(values));
  }
  return out;
}

std::vector<std::pair<int, int>> SelectRuns(const UniformLog& log, const std::vector<TimeWindow>& windows) {
  std::vector<char> selected(log.size, windows.empty() ? 1 : 0);
  for (const TimeWindow& w : windows) {
    for (int k = 0; k < log.size; ++k) {
      const double tk = log.time(k);
      if (tk >= w.begin_s - kGridSlack && tk <= w.end_s + kGridSlack) selected[k] = 1;
    }
  }
  std::vector<std::pair<int, int>> runs;
  int k = 0;
  while (k < log.size) {
    if (!(selected[k] && log.valid[k])) {
      ++k;
      continue;
    }
    const int first = k;
    while (k < log.size && selected[k] && log.valid[k]) ++k;
    runs.emplace_back(first, k - first);
  }
  return runs;
}

void ZeroPhaseLowPass(double dt, double cutoff_hz, std::vector<double>* values,
                      const std::vector<std::pair<int, int>>& runs) {
  const double nyquist = 0.5 / dt;
  if (!(cutoff_hz > 0.0 && cutoff_hz < nyquist)) {
    throw InputError("low-pass cutoff " + std::to_string(cutoff_hz) +
                     " Hz: must be between 0 and "
                     "the Nyquist frequency " +
                     std::to_string(nyquist) + " Hz");
  }
  // Bilinear transform with prewarping of the analogue Butterworth prototype.
  const double k = std::tan(M_PI * cutoff_hz * dt);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  const double b0 = k * k * norm, b1 = 2.0 * b0, b2 = b0;
  const double a1 = 2.0 * (k * k - 1.0) * norm, a2 = (1.0 - std::sqrt(2.0) * k + k * k) * norm;
  auto filter = [&](std::vector<double>* x) {
    // Transposed direct form II, started in steady state at the first value.
    const double x0 = x->front();
    double z2 = (b2 - a2) * x0;
    double z1 = (b1 - a1) * x0 + z2;
    for (double& v : *x) {
      const double in = v;
      const double y = b0 * in + z1;
      z1 = b1 * in - a1 * y + z2;
      z2 = b2 * in - a2 * y;
      v = y;
    }
  };
  // In double first: for a cutoff far below the sample rate the pad (capped by each run's
  // length below) exceeds an int.
  const double pad_periods = std::ceil(kPadCutoffPeriods / (cutoff_hz * dt));
  const int pad_wanted = pad_periods < static_cast<double>(std::numeric_limits<int>::max())
                             ? static_cast<int>(pad_periods)
                             : std::numeric_limits<int>::max();
  for (const auto& [first, count] : runs) {
    if (count < 2) continue;
    const int pad = std::min(count - 1, pad_wanted);
    std::vector<double> x(count + 2 * pad);
    const double* v = values->data() + first;
    for (int i = 0; i < pad; ++i) x[i] = 2.0 * v[0] - v[pad - i];
    for (int i = 0; i < count; ++i) x[pad + i] = v[i];
    for (int i = 0; i < pad; ++i) x[pad + count + i] = 2.0 * v[count - 1] - v[count - 2 - i];
    filter(&x);
    std::reverse(x.begin(), x.end());
    filter(&x);
    std::reverse(x.begin(), x.end());
    for (int i = 0; i < count; ++i) (*values)[first + i] = x[pad + i];
  }
}

void RemoveRunMeans(const std::vector<std::string>& names, const std::vector<std::pair<int, int>>& runs,
                    UniformLog* log) {
  for (const std::string& name : names) {
    std::vector<double>* values = log->Find(name);
    if (values == nullptr) continue;
    for (const auto& [first, count] : runs) {
      double mean = 0.0;
      for (int i = 0; i < count; ++i) mean += (*values)[first + i];
      mean /= count;
      for (int i = 0; i < count; ++i) (*values)[first + i] -= mean;
    }
  }
}

}  // namespace ident
}  // namespace heli
