#include "runtime/simulation/oscillation.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <string>

#include "runtime/common/errors.h"

namespace heli {
namespace {

// At most this many swings are fitted (the first ones carry the decay; later ones add
// little and cost a search each).
constexpr int kMaxSwings = 12;

int PowerOfTwoAtLeast(int n) {
  int p = 1;
  while (p < n) p *= 2;
  return p;
}

// Weighted least-squares slope and intercept of y against x (weights w; empty: all 1).
void FitLine(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w, double* slope,
             double* intercept) {
  const int n = static_cast<int>(x.size());
  auto weight = [&](int i) { return w.empty() ? 1.0 : w[i]; };
  double sw = 0.0, mx = 0.0, my = 0.0;
  for (int i = 0; i < n; ++i) {
    sw += weight(i);
    mx += weight(i) * x[i];
    my += weight(i) * y[i];
  }
  mx /= sw;
  my /= sw;
  double sxy = 0.0, sxx = 0.0;
  for (int i = 0; i < n; ++i) {
    sxy += weight(i) * (x[i] - mx) * (y[i] - my);
    sxx += weight(i) * (x[i] - mx) * (x[i] - mx);
  }
  *slope = sxx > 0.0 ? sxy / sxx : 0.0;
  *intercept = my - *slope * mx;
}

// Arrays aligned as FFTW's SIMD code wants them (a plan runs on arrays aligned as those it
// was made with: all come from fftw_malloc).
struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
using RealArray = std::unique_ptr<double[], FftwFree>;
using ComplexArray = std::unique_ptr<fftw_complex[], FftwFree>;

// What every record of `n` samples needs that does not depend on its values, made once per
// length for the whole process (every detector of every run of a campaign analyses
// records of the same length): the transforms' sizes, their FFTW plans and the Hann lag
// window.  FFTW_ESTIMATE plans measure nothing: the same plan, and so the same figures, on
// every run.
struct RecordTransforms {
  int max_lag = 0;
  int nfft = 0;                  // the autocorrelation's transforms, zero-padded: the lags do not wrap
  int nspec = 0;                 // the smoothed periodogram's
  fftw_plan forward = nullptr;   // real nfft -> half spectrum
  fftw_plan inverse = nullptr;   // half spectrum -> real nfft (unscaled)
  fftw_plan spectrum = nullptr;  // real nspec -> half spectrum
  std::vector<double> hann;      // the lag window, lags 0..max_lag
};

// The transforms of records of `n` samples (n >= 8).  FFTW's planner is not thread-safe
// (campaigns analyse on several threads): plans are made under a lock; executing them on
// other arrays (the new-array interface) is thread-safe.  Never freed: the plans live
// as long as the process.
const RecordTransforms& TransformsFor(int n) {
  static std::mutex mutex;
  static auto* made = new std::map<int, std::unique_ptr<const RecordTransforms>>;
  const std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<const RecordTransforms>& found = (*made)[n];
  if (found) return *found;
  auto t = std::make_unique<RecordTransforms>();
  t->max_lag = n / 2;
  t->nfft = PowerOfTwoAtLeast(2 * n);
  t->nspec = PowerOfTwoAtLeast(2 * t->max_lag);
  const RealArray real(fftw_alloc_real(t->nfft));
  const ComplexArray half(fftw_alloc_complex(t->nfft / 2 + 1));
  t->forward = fftw_plan_dft_r2c_1d(t->nfft, real.get(), half.get(), FFTW_ESTIMATE);
  t->inverse = fftw_plan_dft_c2r_1d(t->nfft, half.get(), real.get(), FFTW_ESTIMATE);
  t->spectrum = fftw_plan_dft_r2c_1d(t->nspec, real.get(), half.get(), FFTW_ESTIMATE);
  if (t->forward == nullptr || t->inverse == nullptr || t->spectrum == nullptr) {
    throw NumericalError("oscillation figures: FFTW made no plan for " + std::to_string(t->nfft) + " points");
  }
  t->hann.resize(t->max_lag + 1);
  for (int k = 0; k <= t->max_lag; ++k) t->hann[k] = 0.5 * (1.0 + std::cos(M_PI * k / t->max_lag));
  found = std::move(t);
  return *found;
}

// The window to show of an input: oscillatory ones first, by excess; then by amplitude x
// (1 - damping), the most oscillation-like.
bool Worse(const OscillationFigures& a, const OscillationFigures& b) {
  if (a.oscillatory != b.oscillatory) return a.oscillatory;
  if (a.oscillatory) return a.excess > b.excess;
  return a.amplitude * (1.0 - std::min(a.damping_ratio, 1.0)) > b.amplitude * (1.0 - std::min(b.damping_ratio, 1.0));
}

}  // namespace

struct OscillationAnalyzer::Buffers {
  int n = 0;  // the record length `transforms` are of
  const RecordTransforms* transforms = nullptr;
  int capacity_nfft = 0, capacity_nspec = 0;  // sizes the arrays hold
  RealArray real;                             // detrended samples, zero-padded; then lag sums x nfft
  ComplexArray transform;                     // their half spectrum, then its power
  RealArray lagged;                           // rho x the Hann lag window, made even
  ComplexArray spectrum;                      // the smoothed periodogram (real)
  std::vector<double> rho;                    // autocorrelation, lags 0..n/2

  // The transforms of records of `length` samples, and arrays that hold them.
  const RecordTransforms& For(int length) {
    if (length != n) {
      transforms = &TransformsFor(length);
      n = length;
    }
    const RecordTransforms& t = *transforms;
    if (t.nfft > capacity_nfft) {
      real.reset(fftw_alloc_real(t.nfft));
      transform.reset(fftw_alloc_complex(t.nfft / 2 + 1));
      capacity_nfft = t.nfft;
    }
    if (t.nspec > capacity_nspec) {
      lagged.reset(fftw_alloc_real(t.nspec));
      spectrum.reset(fftw_alloc_complex(t.nspec / 2 + 1));
      capacity_nspec = t.nspec;
    }
    return t;
  }
};

OscillationAnalyzer::OscillationAnalyzer(const OscillationCriterion& criterion)
    : criterion_(criterion), buffers_(std::make_unique<Buffers>()) {}
OscillationAnalyzer::~OscillationAnalyzer() = default;
OscillationAnalyzer::OscillationAnalyzer(OscillationAnalyzer&&) noexcept = default;
OscillationAnalyzer& OscillationAnalyzer::operator=(OscillationAnalyzer&&) noexcept = default;

OscillationFigures OscillationAnalyzer::Analyze(const double* samples, int n, double dt) {
  OscillationFigures none;
  const int max_lag = n / 2;
  if (n < 8 || !(dt > 0.0) || max_lag < 4) return none;
  Buffers& b = *buffers_;

  // The linear trend out (the manoeuvre's slow part; what remains is what swings).
  double mean = 0.0;
  for (int i = 0; i < n; ++i) mean += samples[i];
  mean /= n;
  const double centre = 0.5 * (n - 1);
  double sty = 0.0, stt = 0.0;
  for (int i = 0; i < n; ++i) {
    sty += (i - centre) * (samples[i] - mean);
    stt += (i - centre) * (i - centre);
  }
  const double slope = sty / stt;
  const RecordTransforms& t = b.For(n);
  const int nfft = t.nfft;
  double* real = b.real.get();
  std::fill(real + n, real + nfft, 0.0);
  double low = 0.0, high = 0.0;
  for (int i = 0; i < n; ++i) {
    const double y = samples[i] - mean - slope * (i - centre);
    real[i] = y;
    low = std::min(low, y);
    high = std::max(high, y);
  }
  if (!std::isfinite(high - low) || high - low <= 0.0) return none;

  // Autocorrelation (unbiased: a sustained oscillation's does not decay) through the
  // power spectrum (FFTW's inverse is unscaled: 1 / nfft, a power of two, scales exactly).
  fftw_complex* transform = b.transform.get();
  fftw_execute_dft_r2c(t.forward, real, transform);
  for (int k = 0; k <= nfft / 2; ++k) {
    transform[k][0] = transform[k][0] * transform[k][0] + transform[k][1] * transform[k][1];
    transform[k][1] = 0.0;
  }
  fftw_execute_dft_c2r(t.inverse, transform, real);
  const double unscale = 1.0 / nfft;
  const double variance = real[0] * unscale / n;
  if (!(variance > 0.0) || !std::isfinite(variance)) return none;
  b.rho.resize(max_lag + 1);
  for (int k = 0; k <= max_lag; ++k) b.rho[k] = real[k] * unscale / (n - k) / variance;
  const std::vector<double>& rho = b.rho;

  // Dominant frequency: the periodogram smoothed by a Hann lag window over the lags kept
  // (Blackman-Tukey), between two periods in the lags and the Nyquist frequency.
  const int nspec = t.nspec;
  double* lagged = b.lagged.get();
  std::fill(lagged + max_lag + 1, lagged + std::max(max_lag + 1, nspec - max_lag), 0.0);
  for (int k = 0; k <= max_lag; ++k) {
    lagged[k] = rho[k] * t.hann[k];
    if (k > 0) lagged[nspec - k] = lagged[k];
  }
  fftw_execute_dft_r2c(t.spectrum, lagged, b.spectrum.get());
  const fftw_complex* spectrum = b.spectrum.get();
  const int first_bin = static_cast<int>(std::ceil(2.0 * nspec / max_lag));
  const int last_bin = nspec / 2;
  if (first_bin > last_bin) return none;
  int peak = first_bin;
  for (int k = first_bin; k <= last_bin; ++k) {
    if (spectrum[k][0] > spectrum[peak][0]) peak = k;
  }
  double offset = 0.0;
  if (peak > first_bin && peak < last_bin) {
    const double a = spectrum[peak - 1][0], c = spectrum[peak][0], d = spectrum[peak + 1][0];
    const double curvature = a - 2.0 * c + d;
    if (curvature < 0.0) offset = std::clamp(0.5 * (a - d) / curvature, -0.5, 0.5);
  }
  double frequency_hz = (peak + offset) / (nspec * dt);

  // The extrema of the autocorrelation at the half periods (troughs at the odd ones), each
  // searched within a quarter period of where it should be.
  const double half_period = 1.0 / (2.0 * frequency_hz * dt);  // [samples]
  std::vector<int> extremum_lag;
  std::vector<double> extremum;
  for (int j = 1; j <= kMaxSwings + 1; ++j) {
    const int lo = std::max(1, static_cast<int>(std::ceil((j - 0.5) * half_period)));
    const int hi = std::min(max_lag, static_cast<int>(std::floor((j + 0.5) * half_period)));
    if (hi < lo) break;
    int at = lo;
    for (int k = lo; k <= hi; ++k) {
      if (j % 2 == 1 ? rho[k] < rho[at] : rho[k] > rho[at]) at = k;
    }
    extremum_lag.push_back(at);
    extremum.push_back(rho[at]);
  }

  // Noise of the autocorrelation beyond its initial lobe, were the input not oscillating:
  // Bartlett's standard error with the lobe's correlation, (1 + 2 sum rho_i^2) / n.
  double lobe = 0.0;
  for (int k = 1; k <= max_lag && rho[k] > 0.0; ++k) lobe += rho[k] * rho[k];
  const double floor = criterion_.significance * std::sqrt(2.0) * std::sqrt((1.0 + 2.0 * lobe) / n);

  // Swings: trough to peak, peak to trough, ..., each significant, until the first that is not.
  std::vector<double> swing_lag_s, log_swing, swing_weight;
  for (size_t j = 0; j + 1 < extremum.size() && static_cast<int>(log_swing.size()) < kMaxSwings; ++j) {
    const double swing = (j % 2 == 0 ? 1.0 : -1.0) * (extremum[j + 1] - extremum[j]);
    if (!(swing > floor)) break;
    swing_lag_s.push_back(0.5 * (extremum_lag[j] + extremum_lag[j + 1]) * dt);
    log_swing.push_back(std::log(swing));
    swing_weight.push_back(swing * swing);  // var(log swing) ~ (noise / swing)^2
  }
  const int swings = static_cast<int>(log_swing.size());
  if (swings < 2) return none;

  // The frequency from the extrema's spacing (finer than the spectrum's bins); the decay of
  // the swings exp(-sigma tau) gives the damping, their envelope at lag 0 the share.
  std::vector<double> index(swings + 1), lag_s(swings + 1);
  for (int j = 0; j <= swings; ++j) {
    index[j] = j;
    lag_s[j] = extremum_lag[j] * dt;
  }
  double half_period_s = 0.0, unused = 0.0;
  FitLine(index, lag_s, {}, &half_period_s, &unused);
  if (half_period_s > 0.0) frequency_hz = 1.0 / (2.0 * half_period_s);
  double decay = 0.0, log_envelope = 0.0;
  FitLine(swing_lag_s, log_swing, swing_weight, &decay, &log_envelope);
  const double sigma = std::max(0.0, -decay);
  const double omega = 2.0 * M_PI * frequency_hz;
  OscillationFigures f;
  f.frequency_hz = frequency_hz;
  f.damping_ratio = sigma / std::hypot(sigma, omega);
  // A swing spans the envelope a quarter period before and after its middle lag:
  // E(tau) (exp(x) + exp(-x)), x = sigma pi / (2 omega).
  f.variance_share = std::clamp(std::exp(log_envelope) / (2.0 * std::cosh(sigma * M_PI / (2.0 * omega))), 0.0, 1.0);
  f.amplitude = std::min(std::sqrt(2.0 * variance * f.variance_share), 0.5 * (high - low));
  f.swings = swings;
  const OscillationCriterion& c = criterion_;
  const bool reliable = swings >= c.min_swings && f.variance_share >= c.min_variance_share;
  f.oscillatory = reliable && f.amplitude >= c.min_amplitude && f.damping_ratio <= c.max_damping_ratio;
  f.excess = reliable ? std::max(0.0, f.amplitude / c.min_amplitude - 1.0) *
                            std::max(0.0, 1.0 - f.damping_ratio / c.max_damping_ratio)
                      : 0.0;
  return f;
}

OscillationDetector::OscillationDetector(double sample_period_s, const OscillationCriterion& criterion)
    : dt_(sample_period_s), analyzer_(criterion) {
  if (!(sample_period_s > 0.0) || !(criterion.window_s > 0.0) || !(criterion.hop_s > 0.0)) {
    throw InputError("oscillation detector: the sample period, window and hop must be > 0");
  }
  window_ = std::max(8, static_cast<int>(std::lround(criterion.window_s / sample_period_s)));
  hop_ = std::max(1, static_cast<int>(std::lround(criterion.hop_s / sample_period_s)));
  ring_.assign(window_, 0.0);
  times_.assign(window_, 0.0);
}

void OscillationDetector::Add(double t, double value) {
  ring_[count_ % window_] = value;
  times_[count_ % window_] = t;
  ++count_;
  ++since_analysis_;
  if (count_ >= window_ && (count_ == window_ || since_analysis_ >= hop_)) AnalyzeLast(window_);
}

void OscillationDetector::AnalyzeLast(int n) {
  scratch_.resize(n);
  const long first = count_ - n;
  for (int i = 0; i < n; ++i) scratch_[i] = ring_[(first + i) % window_];
  OscillationFigures f = analyzer_.Analyze(scratch_.data(), n, dt_);
  f.window_start_s = times_[first % window_];
  since_analysis_ = 0;
  ++windows_;
  if (f.oscillatory) ++oscillatory_windows_;
  if (windows_ == 1 || Worse(f, worst_)) worst_ = f;
}

OscillationFigures OscillationDetector::Finish() {
  const OscillationCriterion& c = analyzer_.criterion();
  if (count_ < window_) {
    if (windows_ == 0 && count_ * dt_ >= c.min_window_s - 1e-9) AnalyzeLast(static_cast<int>(count_));
  } else if (2 * since_analysis_ > hop_) {
    AnalyzeLast(window_);  // a last window ending with the last sample (the end within half a hop)
  }
  OscillationFigures f = worst_;
  f.windows = windows_;
  f.oscillatory_windows = oscillatory_windows_;
  f.oscillating = windows_ > 0 && oscillatory_windows_ >= std::min(c.min_windows, windows_);
  return f;
}

}  // namespace heli
