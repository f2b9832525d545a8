// heli freq-response LOG --mapping MAP --inputs A,B --outputs C,D [...]: frequency responses
// with coherence from a flight log (identification/frequency_domain/spectral_estimation.h), as text, as the
// JSON file the frequency-domain fit reads (identification/frequency_domain/frequency_response.h) and as
// Bode plots with coherence.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "apps/heli/identification/cli_support.h"
#include "apps/heli/plots.h"
#include "identification/pipeline/frequency_pipeline.h"
#include "identification/report/fit_report.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/atomic_file.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/json_text.h"

namespace heli {
namespace cli {
namespace {

using Json = nlohmann::ordered_json;

// The command line of `heli freq-response`, bound to the fields of the log request and the
// spectral options (so --help shows their defaults); lists and ranges are parsed in Run().
struct FreqResponseArgs {
  ident::LogRequest request;
  ident::SpectralOptions options;
  std::string inputs, outputs;
  std::string conditioning = "siso";
  std::vector<double> time_range_s, frequency_range_rad_s;
  double coherence_threshold = 0.6;
  std::string json, report;
};

// Contiguous bands where the coherence reaches the threshold: "0.31-6.2 rad/s (35 points)".
std::string CoherentBands(const ident::FrequencyResponse& r, double threshold) {
  std::string text;
  int bands = 0;
  const std::size_t n = r.coherence.size();
  for (std::size_t k = 0; k < n;) {
    if (r.coherence[k] < threshold) {
      ++k;
      continue;
    }
    std::size_t end = k;
    while (end + 1 < n && r.coherence[end + 1] >= threshold) ++end;
    if (bands < 8) {
      text += (bands ? ", " : "") + FormatNumber(r.frequency_rad_s[k], 3) + "-" +
              FormatNumber(r.frequency_rad_s[end], 3) + " rad/s (" + std::to_string(end - k + 1) + " points)";
    }
    ++bands;
    k = end + 1;
  }
  if (bands == 0) return "nowhere";
  if (bands > 8) text += ", and " + std::to_string(bands - 8) + " more bands";
  return text;
}

void PrintPair(const ident::FrequencyResponse& r, const std::vector<double>& multiple, bool miso, double threshold) {
  std::printf("\n%s -> %s [%s per %s], %s coherence\n", r.input.c_str(), r.output.c_str(), r.output_unit.c_str(),
              r.input_unit.c_str(), miso ? "partial (conditioned on the other inputs)" : "ordinary");
  std::printf("  coherence >= %.2g: %s\n", threshold, CoherentBands(r, threshold).c_str());
  std::printf("  %10s %10s %11s %10s %10s", "w [rad/s]", "|H| [dB]", "phase [deg]", "coherence", "rand. err");
  std::printf(miso ? " %10s\n" : "\n", "multiple");
  const std::vector<double> db = r.MagnitudeDb(), phase = r.PhaseDeg();
  for (const double target : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0}) {
    if (target < r.frequency_rad_s.front() || target > r.frequency_rad_s.back()) continue;
    std::size_t k = 0;
    for (std::size_t i = 0; i < r.frequency_rad_s.size(); ++i) {
      if (std::abs(std::log(r.frequency_rad_s[i] / target)) < std::abs(std::log(r.frequency_rad_s[k] / target))) k = i;
    }
    std::printf("  %10.3f %10.2f %11.1f %10.3f %10.3f", r.frequency_rad_s[k], db[k], phase[k], r.coherence[k],
                r.random_error[k]);
    if (miso) std::printf(" %10.3f", multiple[k]);
    std::printf("\n");
  }
}

void Run(const FreqResponseArgs& args) {
  ident::FrequencyResponseRequest request;
  request.log = args.request;
  request.inputs = SplitList(args.inputs, "--inputs");
  request.outputs = SplitList(args.outputs, "--outputs");
  request.options = args.options;
  request.options.conditioning = args.conditioning == "miso" ? ident::Conditioning::kMiso : ident::Conditioning::kSiso;
  request.time_range_s = args.time_range_s;
  request.frequency_range_rad_s = args.frequency_range_rad_s;
  // Every output is checked before the estimation and written after it, all or none.
  CommandOutputs output_files({request.log.log_path, request.log.mapping_path});
  std::ostream* json_file = output_files.File("--json", args.json);
  const bool report_wanted = output_files.Directory("--report", args.report);
  const ident::FrequencyResponseReport report = ident::RunFrequencyResponses(request);
  const ident::SpectralResult& result = report.result;

  std::printf("Frequency responses of %s (mapping %s), %s conditioning\n", request.log.log_path.c_str(),
              request.log.mapping_path.c_str(), args.conditioning.c_str());
  std::printf("%d samples at %.6g Hz in %d run(s); Hann windows, %.0f %% overlap, composite of:\n", report.samples,
              1.0 / report.dt, static_cast<int>(report.runs.size()), 100.0 * report.options.overlap);
  for (const ident::SpectralWindow& w : result.windows) {
    std::printf("  window %7.3f s: %4d segments, %6.1f independent averages, used from %.3g rad/s\n", w.length_s,
                w.segments, w.independent_averages, w.min_frequency_rad_s);
  }
  const bool miso = report.options.conditioning == ident::Conditioning::kMiso;
  for (std::size_t p = 0; p < result.set.pairs.size(); ++p) {
    PrintPair(result.set.pairs[p], result.multiple_coherence[p], miso, args.coherence_threshold);
  }
  for (const std::string& n : report.notes) std::printf("note: %s\n", n.c_str());
  for (const std::string& w : result.warnings) std::printf("WARNING: %s\n", w.c_str());

  const Json json = ident::FrequencyResponseReportJson(report);
  if (json_file) *json_file << JsonText(json, 1) << "\n";
  if (report_wanted) {
    ident::MakeDirectory(args.report);
    WriteFileAtomically(args.report + "/frequency_response.json", JsonText(json, 1) + "\n");
    DrawFrequencyResponsePlots(args.report);
  }
  output_files.Commit();
}

void AddSpectralOptions(CLI::App& command, ident::SpectralOptions* options) {
  const std::string group = "Spectral estimation";
  command.add_option("--window-s", options->window_s, "window lengths [s], comma-separated (default: automatic)")
      ->delimiter(',')
      ->group(group);
  command.add_option("--windows", options->automatic_windows, "number of automatic windows")
      ->check(CLI::Range(1, ident::kMaxSpectralWindows))
      ->capture_default_str()
      ->group(group);
  command
      .add_option("--longest-window-fraction", options->longest_window_fraction,
                  "longest automatic window / longest run of valid samples [1]")
      ->check(InRange(1e-3, 0.5))
      ->capture_default_str()
      ->group(group);
  command
      .add_option("--shortest-window-ratio", options->shortest_window_ratio, "shortest / longest automatic window [1]")
      ->check(InRange(1e-3, 1.0))
      ->capture_default_str()
      ->group(group);
  command.add_option("--overlap", options->overlap, "fraction of a window shared with the next segment [1]")
      ->check(InRange(0.0, 0.9))
      ->capture_default_str()
      ->group(group);
  command
      .add_option("--min-periods", options->min_periods_per_window,
                  "a window of length T is used from 2 pi this / T rad/s [1]")
      ->check(InRange(0.5, 100.0))
      ->capture_default_str()
      ->group(group);
  command.add_option("--frequency-points", options->frequency_points, "log-spaced frequency points")
      ->check(CLI::Range(2, ident::kMaxFrequencyPoints))
      ->capture_default_str()
      ->group(group);
  command.add_option("--fft-padding", options->fft_padding, "FFT length >= this times the window's samples")
      ->check(CLI::Range(1, 64))
      ->capture_default_str()
      ->group(group);
  command
      .add_option("--min-reciprocal-condition", options->min_reciprocal_condition,
                  "MISO: frequencies where the normalised input spectral matrix is worse are left out [1]")
      ->check(InRange(0.0, 1.0))
      ->capture_default_str()
      ->group(group);
}

}  // namespace

void AddFreqResponseCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "freq-response",
      "Frequency responses with coherence from a flight log (Welch spectra, composite of several windows, SISO "
      "or MISO conditioning), as text, JSON and Bode plots");
  auto args = std::make_shared<FreqResponseArgs>();
  ident::LogRequest& request = args->request;
  command->add_option("log", request.log_path, "flight log (.csv or .mat)")->required();
  command->add_option("--mapping", request.mapping_path, "log mapping file (YAML; identification/mappings/)")
      ->required();
  command->add_option("--inputs", args->inputs, "input signals, comma-separated (e.g. delta_lat,delta_lon)")
      ->required();
  command->add_option("--outputs", args->outputs, "output signals, comma-separated (e.g. roll_rate,pitch_rate)")
      ->required();
  command
      ->add_option("--conditioning", args->conditioning,
                   "siso: each input alone (ordinary coherence); miso: all inputs jointly, H = Gxx^-1 Gxy "
                   "(partial coherence), for correlated inputs")
      ->check(CLI::IsMember({"siso", "miso"}))
      ->capture_default_str();
  command->add_option("--time-range-s", args->time_range_s, "A,B: use the log from A to B [s]")
      ->delimiter(',')
      ->expected(2);
  command
      ->add_option("--frequency-range-rad-s", args->frequency_range_rad_s,
                   "LO,HI: frequency grid [rad/s] (default: what the longest window resolves to Nyquist)")
      ->delimiter(',')
      ->expected(2);
  command
      ->add_option("--coherence-threshold", args->coherence_threshold,
                   "the text output lists the bands where the coherence reaches this")
      ->check(InRange(0.0, 1.0))
      ->capture_default_str();
  command->add_option("--json", args->json, "write the responses as JSON to this file");
  command->add_option("--report", args->report, "write a report directory (JSON, Bode plots with coherence)");
  command->add_option("--sample-rate", request.sample_rate_hz, "resampling rate [Hz] (0: from the mapping or the log)")
      ->check(NonNegative());
  command->add_option("--lowpass", request.lowpass_hz, "zero-phase low-pass cutoff [Hz] for every signal (0: none)")
      ->check(NonNegative());
  AddSpectralOptions(*command, &args->options);
  command->callback([args] { Run(*args); });
}

}  // namespace cli
}  // namespace heli
