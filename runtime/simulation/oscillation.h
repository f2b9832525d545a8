// Oscillation figures of a control input: the dominant oscillation's frequency, amplitude and
// damping ratio in sliding windows, from the autocorrelation of the input with its linear
// trend removed, and whether the input oscillates (docs/simulator.md#oscillations).
//
// The autocorrelation of a linear system's response to broadband excitation is a sum of
// decaying cosines with the system's modal frequencies and damping ratios (the natural
// excitation technique, James, Carne and Lauffer 1993), and that of a sustained oscillation
// does not decay.  In each window, the periodogram smoothed by a Hann lag window gives the
// dominant frequency; the autocorrelation's extrema at its half periods give the swings
// (peak minus neighbouring trough) that stand above the autocorrelation's noise (Bartlett's
// standard error of the initial lobe); the decay of the swings gives the damping, their
// envelope at lag 0 the oscillation's share of the variance and so its amplitude.  A window
// is oscillatory when the autocorrelation swings significantly for at least two periods and
// the oscillation is large, lightly damped and most of the input's fluctuation; an input
// oscillates when at least two windows are.  Following turbulence through a well-damped loop
// gives an autocorrelation that decays within a period: no oscillation.
#pragma once

#include <memory>
#include <vector>

namespace heli {

// When a window is oscillatory (defaults: docs/simulator.md#oscillations gives the why).
struct OscillationCriterion {
  double window_s = 20.0;           // sliding window; its autocorrelation reaches half of it [s]
  double hop_s = 5.0;               // from one window's start to the next [s]
  double min_window_s = 4.0;        // shorter records give no figures [s]
  double min_amplitude = 0.1;       // [input units]: the swing of 0.2 (a tenth of [-1, 1]) of a half period
  double max_damping_ratio = 0.1;   // the autocorrelation keeps > 53 % per period
  double min_variance_share = 0.5;  // the oscillation carries most of the fluctuation
  int min_swings = 4;               // significant swings of the autocorrelation: two periods
  double significance = 2.0;        // a swing counts above this many standard errors (of the difference)
  int min_windows = 2;              // oscillatory windows that make an oscillating input (all if fewer)
};

// The dominant oscillation of a window, or of an input over its windows (the window shown).
struct OscillationFigures {
  double frequency_hz = 0.0;    // 0: no oscillation found
  double amplitude = 0.0;       // sqrt(2) x its RMS, at most half the window's range [input units]
  double damping_ratio = 1.0;   // 1: no oscillation found (the autocorrelation does not swing)
  double variance_share = 0.0;  // its fraction of the window's variance (trend removed)
  int swings = 0;               // significant swings of the autocorrelation
  double window_start_s = 0.0;  // start of the window these figures are of
  bool oscillatory = false;     // this window meets the criterion
  // How far inside the criterion: (A / A_min - 1)+ (1 - zeta / zeta_max)+ when the swings and the
  // share are enough, else 0 (continuous in amplitude and damping: the tuner's price).
  double excess = 0.0;
  // Over an input's windows (OscillationDetector::Finish).
  int windows = 0;
  int oscillatory_windows = 0;
  bool oscillating = false;  // at least min(min_windows, windows) oscillatory windows
};

// The figures of one record of `n` samples at period `dt` (no windows: the record is one).
// Scratch buffers are kept between calls; not thread-safe.
class OscillationAnalyzer {
 public:
  explicit OscillationAnalyzer(const OscillationCriterion& criterion = {});
  ~OscillationAnalyzer();
  OscillationAnalyzer(OscillationAnalyzer&&) noexcept;
  OscillationAnalyzer& operator=(OscillationAnalyzer&&) noexcept;

  OscillationFigures Analyze(const double* samples, int n, double dt);
  const OscillationCriterion& criterion() const { return criterion_; }

 private:
  struct Buffers;  // the FFT and its buffers (oscillation.cc)
  OscillationCriterion criterion_;
  std::unique_ptr<Buffers> buffers_;
};

// Sliding windows over a uniformly sampled input (one Add per sample, period dt): the
// figures of every window, and of the input the worst window's (the oscillatory window
// of largest excess, else the window of largest amplitude x (1 - damping)).
class OscillationDetector {
 public:
  explicit OscillationDetector(double sample_period_s, const OscillationCriterion& criterion = {});
  void Add(double t, double value);
  // Analyses what the last window left (a record shorter than a window is analysed whole
  // if at least min_window_s long) and returns the input's figures.
  OscillationFigures Finish();

 private:
  void AnalyzeLast(int n);

  double dt_;
  OscillationAnalyzer analyzer_;
  int window_ = 0, hop_ = 0;
  std::vector<double> ring_, times_;  // the last window_ samples and their times
  std::vector<double> scratch_;
  long count_ = 0, since_analysis_ = 0;
  OscillationFigures worst_;
  int windows_ = 0, oscillatory_windows_ = 0;
};

}  // namespace heli
