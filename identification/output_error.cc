#include "identification/output_error.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <thread>

#include <ceres/ceres.h>
#include <ceres/evaluation_callback.h>
#include <ceres/normal_prior.h>

#include "runtime/errors.h"
#include "identification/signals.h"
#include "runtime/text.h"

namespace heli {
namespace ident {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

template <typename Find>
std::string NameList(int count, const Find& name_of) {
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i) names.push_back(name_of(i));
  return JoinNames(names);
}

// Part of FitData::storage.  Every unknown lives in one buffer in a fixed order, so that
// Ceres, which orders parameter blocks of an elimination group by address, sees them in
// that order wherever malloc puts things: the results are the same bit for bit.
class BlockView {
 public:
  void Bind(double* data, size_t size) {
    data_ = data;
    size_ = size;
  }
  double* data() const { return data_; }
  size_t size() const { return size_; }
  double& operator[](size_t i) const { return data_[i]; }

 private:
  double* data_ = nullptr;
  size_t size_ = 0;
};

// One multiple-shooting segment and its cached simulation.
struct Segment {
  int first = 0;        // first log sample
  int samples = 0;      // residual samples first .. first + samples - 1
  bool linked = false;  // continuity defect to the next segment (simulated one step more)
  std::vector<double> x0_start, bias_start;  // start values, copied into the views below
  BlockView x0;
  BlockView bias;
  SegmentTrajectory trajectory;
  std::vector<double> prepared;  // the unknowns the trajectory was computed for
  bool prepared_valid = false;
  int steps() const { return samples - 1 + (linked ? 1 : 0); }
};

// Everything the cost functions and the evaluation callback share.
struct FitData {
  const IdentModel* model = nullptr;
  const UniformLog* log = nullptr;
  SimulationSetup setup;
  std::vector<std::unique_ptr<SampledSignal>> signals;
  std::vector<int> outputs;                           // positions in simulated_states
  std::vector<const std::vector<double>*> measured;   // per output
  std::vector<double> sigma;                          // per output
  std::vector<int> output_bias_index;                 // per output: entry of out_bias or -1
  std::vector<Segment> segments;
  std::vector<double> storage;                        // every unknown (see BlockView)
  BlockView theta, delays, out_bias;

  // Lays the unknowns out in `storage`: theta, delays, output biases, then per segment
  // its initial state and input biases.
  void Allocate(const std::vector<double>& theta_start, const std::vector<double>& delay_start,
                size_t num_output_biases) {
    size_t size = theta_start.size() + delay_start.size() + num_output_biases;
    for (const Segment& s : segments) size += s.x0_start.size() + s.bias_start.size();
    storage.assign(size, 0.0);
    size_t at = 0;
    auto bind = [&](BlockView* view, const std::vector<double>& start) {
      view->Bind(storage.data() + at, start.size());
      std::copy(start.begin(), start.end(), storage.begin() + at);
      at += start.size();
    };
    bind(&theta, theta_start);
    bind(&delays, delay_start);
    bind(&out_bias, std::vector<double>(num_output_biases, 0.0));
    for (Segment& s : segments) {
      bind(&s.x0, s.x0_start);
      bind(&s.bias, s.bias_start);
    }
  }
  std::vector<double> defect_scale;                   // per simulated state
  double continuity_weight = 0.0;
  DerivativeMethod method = DerivativeMethod::kAnalytic;
  int threads = 1;

  static SegmentUnknowns Unknowns(const double* theta_values, const double* delay_values,
                                  const double* x0_values, const double* bias_values) {
    SegmentUnknowns z;
    z.theta = theta_values;
    z.delays = delay_values;
    z.x0 = x0_values;
    z.biases = bias_values;
    return z;
  }

  // The unknowns of segment j as one vector, to tell whether a cached simulation is current.
  static std::vector<double> Pack(const SimulationSetup& setup, const SegmentUnknowns& z) {
    std::vector<double> v;
    auto append = [&v](const double* p, size_t n) { v.insert(v.end(), p, p + n); };
    if (!setup.free_parameters.empty()) append(z.theta, setup.free_parameters.size());
    if (!setup.delayed_inputs.empty()) append(z.delays, setup.delayed_inputs.size());
    append(z.x0, setup.simulated_states.size());
    if (!setup.bias_inputs.empty()) append(z.biases, setup.bias_inputs.size());
    return v;
  }

  void Simulate(Segment* s, const SegmentUnknowns& z, bool jacobians) const {
    SimulateSegment(setup, s->first, s->steps(), z, jacobians, method, &s->trajectory);
    s->prepared = Pack(setup, z);
    s->prepared_valid = true;
  }

  // Brings segment j up to date for the given unknowns (called from cost functions when
  // Ceres evaluates at a point the callback did not prepare).
  const SegmentTrajectory& Ensure(int j, const SegmentUnknowns& z, bool jacobians) {
    Segment& s = segments[j];
    const std::vector<double> now = Pack(setup, z);
    if (!s.prepared_valid || now != s.prepared || (jacobians && !s.trajectory.has_sensitivities)) {
      Simulate(&s, z, jacobians);
    }
    return s.trajectory;
  }

  SegmentUnknowns CurrentUnknowns(const Segment& s) const {
    return Unknowns(theta.data(), delays.data(), s.x0.data(), s.bias.data());
  }

  // Simulates every segment at the current values of the parameter blocks.
  void SimulateAll(bool jacobians) {
    const int count = static_cast<int>(segments.size());
    auto work = [&](int worker, int workers) {
      for (int j = worker; j < count; j += workers) Simulate(&segments[j], CurrentUnknowns(segments[j]), jacobians);
    };
    const int workers = std::max(1, std::min(threads, count));
    if (workers == 1) {
      work(0, 1);
      return;
    }
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work, w, workers);
    work(0, workers);
    for (std::thread& t : pool) t.join();
  }
};

// Ceres notifies this before each evaluation: one simulation per segment serves the
// residual blocks of all its samples.
class SimulationCallback : public ceres::EvaluationCallback {
 public:
  explicit SimulationCallback(FitData* data) : data_(data) {}
  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override {
    bool current = !new_evaluation_point;
    for (const Segment& s : data_->segments) {
      current = current && s.prepared_valid && (!evaluate_jacobians || s.trajectory.has_sensitivities) &&
                s.prepared == FitData::Pack(data_->setup, data_->CurrentUnknowns(s));
    }
    if (!current) data_->SimulateAll(evaluate_jacobians);
  }

 private:
  FitData* data_;
};

// What the residual blocks of a segment share: their parameter blocks, in this order
// (absent ones skipped): theta, delays, x0, input biases, then one block of their own
// (output biases for samples, the next segment's x0 for a continuity defect); and the
// segment's simulation, whose sensitivities give their Jacobians.
class SegmentCost : public ceres::CostFunction {
 protected:
  SegmentCost(FitData* data, int segment, int num_residuals, int own_block_size)
      : data_(data), segment_(segment) {
    const SimulationSetup& s = data->setup;
    set_num_residuals(num_residuals);
    int index = 0;
    auto add = [&](int size, int* slot) {
      if (size == 0) return;
      mutable_parameter_block_sizes()->push_back(size);
      *slot = index++;
    };
    add(static_cast<int>(s.free_parameters.size()), &theta_);
    add(static_cast<int>(s.delayed_inputs.size()), &delays_);
    add(static_cast<int>(s.simulated_states.size()), &x0_);
    add(static_cast<int>(s.bias_inputs.size()), &bias_);
    add(own_block_size, &own_);
  }

  // The segment's simulation at `parameters` (simulated now if the evaluation callback
  // did not prepare this point); nullptr if it failed.
  const SegmentTrajectory* Trajectory(double const* const* parameters, bool jacobians) const {
    auto block = [&](int slot) { return slot >= 0 ? parameters[slot] : nullptr; };
    const SegmentTrajectory& t =
        data_->Ensure(segment_, FitData::Unknowns(block(theta_), block(delays_), block(x0_), block(bias_)), jacobians);
    return t.ok ? &t : nullptr;
  }

  // Jacobian row r of every shared block = factor(r) x the sensitivity row row_of(r).
  template <typename RowOf, typename Factor>
  void FillShared(const SegmentTrajectory& t, double** jacobians, const RowOf& row_of, const Factor& factor) const {
    const SimulationSetup& s = data_->setup;
    auto fill = [&](int slot, int offset, int size) {
      if (slot < 0 || jacobians[slot] == nullptr) return;
      for (int r = 0; r < num_residuals(); ++r) {
        for (int c = 0; c < size; ++c) jacobians[slot][r * size + c] = factor(r) * t.sensitivities(row_of(r), offset + c);
      }
    };
    fill(theta_, 0, static_cast<int>(s.free_parameters.size()));
    fill(delays_, s.delay_offset(), static_cast<int>(s.delayed_inputs.size()));
    fill(x0_, s.state_offset(), static_cast<int>(s.simulated_states.size()));
    fill(bias_, s.bias_offset(), static_cast<int>(s.bias_inputs.size()));
  }

  FitData* data_;
  int segment_;
  int theta_ = -1, delays_ = -1, x0_ = -1, bias_ = -1, own_ = -1;
};

// Residuals (measured - simulated - output bias) / sigma of one sample, one per output.
class SampleCost : public SegmentCost {
 public:
  SampleCost(FitData* data, int segment, int sample)
      : SegmentCost(data, segment, static_cast<int>(data->outputs.size()), static_cast<int>(data->out_bias.size())),
        sample_(sample) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const SegmentTrajectory* t = Trajectory(parameters, jacobians != nullptr);
    if (t == nullptr) return false;
    const int ns = static_cast<int>(data_->setup.simulated_states.size());
    const int k = data_->segments[segment_].first + sample_;
    const size_t n_out = data_->outputs.size();
    for (size_t o = 0; o < n_out; ++o) {
      const int b = data_->output_bias_index[o];
      const double bias = b >= 0 ? parameters[own_][b] : 0.0;
      residuals[o] = ((*data_->measured[o])[k] - t->states(data_->outputs[o], sample_) - bias) / data_->sigma[o];
    }
    if (jacobians == nullptr) return true;
    FillShared(*t, jacobians, [&](int o) { return sample_ * ns + data_->outputs[o]; },
               [&](int o) { return -1.0 / data_->sigma[o]; });
    if (own_ >= 0 && jacobians[own_] != nullptr) {
      const size_t size = data_->out_bias.size();
      std::fill(jacobians[own_], jacobians[own_] + n_out * size, 0.0);
      for (size_t o = 0; o < n_out; ++o) {
        const int b = data_->output_bias_index[o];
        if (b >= 0) jacobians[own_][o * size + b] = -1.0 / data_->sigma[o];
      }
    }
    return true;
  }

 private:
  int sample_;
};

// Soft continuity w (x_end,j - x0,j+1) / scale between linked segments.
class DefectCost : public SegmentCost {
 public:
  DefectCost(FitData* data, int segment)
      : SegmentCost(data, segment, static_cast<int>(data->setup.simulated_states.size()),
                    static_cast<int>(data->setup.simulated_states.size())) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const SegmentTrajectory* t = Trajectory(parameters, jacobians != nullptr);
    if (t == nullptr) return false;
    const int ns = num_residuals();
    const int end = data_->segments[segment_].steps();
    const double w = data_->continuity_weight;
    for (int i = 0; i < ns; ++i) {
      residuals[i] = w * (t->states(i, end) - parameters[own_][i]) / data_->defect_scale[i];
    }
    if (jacobians == nullptr) return true;
    FillShared(*t, jacobians, [&](int i) { return end * ns + i; },
               [&](int i) { return w / data_->defect_scale[i]; });
    if (jacobians[own_] != nullptr) {
      std::fill(jacobians[own_], jacobians[own_] + ns * ns, 0.0);
      for (int i = 0; i < ns; ++i) jacobians[own_][i * ns + i] = -w / data_->defect_scale[i];
    }
    return true;
  }
};

std::unique_ptr<ceres::LossFunction> MakeLoss(LossKind kind, double scale) {
  switch (kind) {
    case LossKind::kHuber: return std::make_unique<ceres::HuberLoss>(scale);
    case LossKind::kCauchy: return std::make_unique<ceres::CauchyLoss>(scale);
    case LossKind::kSoftLOne: return std::make_unique<ceres::SoftLOneLoss>(scale);
    case LossKind::kNone: break;
  }
  return nullptr;
}

// Structural dependence of the simulated dynamics, probed with the generated Jacobians
// at a few points of the log: which states, inputs and parameters enter whose rows.
struct Dependence {
  MatrixXd a, b, d;  // |df/dx|, |df/du|, |df/dp| summed over the probe points
};

Dependence Probe(const IdentModel& model, const UniformLog& log, const std::vector<double>& parameters,
                 const std::vector<std::pair<int, int>>& runs) {
  const int n = model.num_states(), m = model.num_inputs(), np = model.num_parameters();
  Dependence dep;
  dep.a = MatrixXd::Zero(n, n);
  dep.b = MatrixXd::Zero(n, m);
  dep.d = MatrixXd::Zero(n, np);
  std::vector<int> probes;
  for (const auto& [first, count] : runs) {
    for (const double fraction : {0.2, 0.5, 0.8}) probes.push_back(first + static_cast<int>(fraction * (count - 1)));
  }
  for (const int k : probes) {
    VectorXd x(n), u(m), f(n);
    // Logged values shifted by small, distinct amounts, so that a structural dependence
    // does not vanish by accident (as d(T sin b)/dT does at b = 0, or d/dK_lat at a zero
    // lateral stick: whether the log excites a parameter is checked separately).
    for (int i = 0; i < n; ++i) {
      const std::vector<double>* s = log.Find(model.state(i).name);
      x(i) = (s != nullptr ? (*s)[k] : 0.0) + 0.011 + 0.0013 * i;
    }
    for (int j = 0; j < m; ++j) {
      const std::vector<double>* s = log.Find(model.input(j).name);
      u(j) = (s != nullptr ? (*s)[k] : 0.0) + 0.021 + 0.0017 * j;
    }
    std::vector<double> exo(std::max(1, model.num_exogenous()));
    for (int e = 0; e < model.num_exogenous(); ++e) {
      const std::vector<double>* s = log.Find(model.exogenous_name(e));
      exo[e] = s != nullptr ? (*s)[k] : model.exogenous_default(e);
    }
    MatrixXd a(n, n), b(n, m), d(n, np);
    double warm = model.InitialWarmStart(parameters.data());
    if (!model.Evaluate(x.data(), u.data(), parameters.data(), exo.data(), &warm, f.data(), a.data(),
                        b.data(), d.data())) {
      throw NumericalError(std::string("model ") + model.name() + " cannot be evaluated at t = " +
                           FormatNumber(log.time(k)) + " s of the log with the initial parameters");
    }
    dep.a += a.cwiseAbs();
    dep.b += b.cwiseAbs();
    dep.d += d.cwiseAbs();
  }
  return dep;
}

// Splits each run into segments of about `length` samples (a short remainder joins the
// last segment).
std::vector<Segment> MakeSegments(const std::vector<std::pair<int, int>>& runs, int length, int minimum,
                                  bool continuity, std::vector<std::string>* warnings, double dt) {
  std::vector<Segment> segments;
  for (const auto& [first, count] : runs) {
    if (count < minimum) {
      warnings->push_back("a run of " + std::to_string(count) + " samples at t = " + FormatNumber(first * dt) +
                          " s is shorter than " + std::to_string(minimum) + " samples and is not used");
      continue;
    }
    const size_t run_begin = segments.size();
    int start = first;
    const int end = first + count;
    while (start < end) {
      int samples = std::min(length, end - start);
      if (end - (start + samples) < length / 2) samples = end - start;
      Segment s;
      s.first = start;
      s.samples = samples;
      segments.push_back(s);
      start += samples;
    }
    // Consecutive segments of one run are joined by continuity defects when asked.
    for (size_t j = run_begin; continuity && j + 1 < segments.size(); ++j) segments[j].linked = true;
  }
  return segments;
}

double RobustScale(std::vector<double> values) {
  for (double& v : values) v = std::abs(v);
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return 1.4826 * values[values.size() / 2];
}

}  // namespace

OutputErrorResult IdentifyOutputError(const IdentModel& model, const UniformLog& log,
                                      const OutputErrorOptions& options) {
  const int n = model.num_states(), m = model.num_inputs(), np = model.num_parameters();
  OutputErrorResult result;
  result.model = model.name();
  auto state_names = [&](int i) { return std::string(model.state(i).name); };
  auto input_names = [&](int i) { return std::string(model.input(i).name); };
  auto parameter_names = [&](int i) { return std::string(model.parameter(i).name); };

  if (static_cast<int>(options.initial_parameters.size()) != np) {
    throw InputError("initial parameters: " + std::to_string(options.initial_parameters.size()) +
                     " values, model " + model.name() + " has " + std::to_string(np));
  }
  if (options.free_parameters.empty() && options.delayed_inputs.empty() && options.output_biases.empty()) {
    throw InputError("nothing to identify: give parameters (--params), delays or output biases");
  }
  if (!(options.segment_s > 0.0)) throw InputError("segment length must be > 0 s");
  if (options.substeps < 1) throw InputError("substeps must be >= 1");
  if (options.hold_inputs && !options.delayed_inputs.empty()) {
    throw InputError("input delays need interpolated inputs; they cannot be estimated with "
                     "zero-order-hold inputs");
  }
  std::vector<std::pair<int, int>> runs = options.runs;
  if (runs.empty()) runs = SelectRuns(log, {});
  if (runs.empty()) throw InputError(log.path + ": no valid samples selected");

  auto FindStateOrThrow = [&](const std::string& name, const std::string& what) {
    const int i = model.FindState(name);
    if (i < 0) {
      throw InputError(what + " '" + name + "' is not a state of model " + model.name() +
                       " (states: " + NameList(n, state_names) + ")");
    }
    return i;
  };
  auto FindInputOrThrow = [&](const std::string& name, const std::string& what) {
    const int j = model.FindInput(name);
    if (j < 0) {
      throw InputError(what + " '" + name + "' is not an input of model " + model.name() +
                       " (inputs: " + NameList(m, input_names) + ")");
    }
    return j;
  };

  FitData data;
  data.model = &model;
  data.log = &log;
  data.method = options.derivatives;
  data.threads = std::max(1, options.threads);
  data.continuity_weight = options.continuity_weight;
  SimulationSetup& setup = data.setup;
  setup.model = &model;
  setup.dt = log.dt;
  setup.substeps = options.substeps;
  setup.hold_inputs = options.hold_inputs;
  setup.parameters = options.initial_parameters;

  // --- free parameters, with bounds and priors ------------------------------------------
  std::vector<double> lower, upper;
  for (const FreeParameter& fp : options.free_parameters) {
    const int l = model.FindParameter(fp.name);
    if (l < 0) {
      throw InputError("--params: '" + fp.name + "' is not a parameter of model " + model.name() +
                       " (parameters: " + NameList(np, parameter_names) + ")");
    }
    if (std::find(setup.free_parameters.begin(), setup.free_parameters.end(), l) != setup.free_parameters.end()) {
      throw InputError("--params: '" + fp.name + "' is listed twice");
    }
    const gen::ParameterInfo& info = model.parameter(l);
    const double initial = setup.parameters[l];
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    if (info.has_lower) lo = info.lower_strict ? info.lower + std::max(1e-9, 1e-3 * std::abs(initial - info.lower)) : info.lower;
    if (info.has_upper) hi = info.upper;
    if (fp.lower) lo = std::max(lo, *fp.lower);
    if (fp.upper) hi = std::min(hi, *fp.upper);
    if (!(lo < hi)) throw InputError("bounds of " + fp.name + ": empty range [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
    if (initial < lo || initial > hi) {
      throw InputError("initial value " + FormatNumber(initial) + " " + info.unit + " of " + fp.name +
                       " is outside its bounds [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
    }
    if (fp.prior && !(fp.prior->std > 0.0)) throw InputError("prior of " + fp.name + ": std must be > 0");
    setup.free_parameters.push_back(l);
    lower.push_back(lo);
    upper.push_back(hi);
  }

  // --- states: simulated, outputs, logged, assumed ---------------------------------------
  std::vector<int> candidates;
  if (options.simulated_states.empty()) {
    for (int i = 0; i < n; ++i) candidates.push_back(i);
  } else {
    for (const std::string& name : options.simulated_states) {
      const int i = FindStateOrThrow(name, "--simulate: state");
      if (std::find(candidates.begin(), candidates.end(), i) == candidates.end()) candidates.push_back(i);
    }
  }
  std::vector<double> assumed(n, kNaN);
  for (const auto& [name, value] : options.assumed_states) {
    const int i = FindStateOrThrow(name, "--assume: state");
    if (std::find(candidates.begin(), candidates.end(), i) != candidates.end() && !options.simulated_states.empty()) {
      throw InputError("--assume: state '" + name + "' is also simulated");
    }
    candidates.erase(std::remove(candidates.begin(), candidates.end(), i), candidates.end());
    assumed[i] = value;
  }
  std::vector<int> output_states;
  if (options.outputs.empty()) {
    for (const int i : candidates) {
      if (log.Find(model.state(i).name) != nullptr) output_states.push_back(i);
    }
  } else {
    for (const std::string& name : options.outputs) {
      const int i = FindStateOrThrow(name, "--outputs: state");
      if (std::find(candidates.begin(), candidates.end(), i) == candidates.end()) {
        throw InputError("--outputs: '" + name + "' is not a simulated state (simulated: " +
                         JoinNames([&] { std::vector<std::string> v; for (int c : candidates) v.push_back(state_names(c)); return v; }()) + ")");
      }
      if (log.Find(name) == nullptr) throw InputError("--outputs: '" + name + "' is not in the log " + log.path);
      output_states.push_back(i);
    }
  }
  if (output_states.empty()) {
    throw InputError("no output: none of the simulated states is in the log " + log.path +
                     " (simulate states the log has, or map them in the mapping file)");
  }

  const Dependence dep = Probe(model, log, setup.parameters, runs);
  // Keep the candidate states from which an output can be reached through the dynamics.
  std::vector<char> keep(n, 0);
  for (const int o : output_states) keep[o] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    for (const int j : candidates) {
      if (keep[j]) continue;
      for (const int i : candidates) {
        if (keep[i] && dep.a(i, j) > 0.0) {
          keep[j] = 1;
          grew = true;
          break;
        }
      }
    }
  }
  std::vector<std::string> pruned;
  for (const int i : candidates) {
    if (keep[i]) {
      setup.simulated_states.push_back(i);
    } else {
      pruned.push_back(state_names(i));
    }
  }
  if (!pruned.empty()) {
    result.notes.push_back("not simulated (they do not affect the outputs): " + JoinNames(pruned));
  }
  const int ns = static_cast<int>(setup.simulated_states.size());
  auto simulated_rows_depend_on = [&](const MatrixXd& matrix, int column) {
    for (const int i : setup.simulated_states) {
      if (matrix(i, column) > 0.0) return true;
    }
    return false;
  };

  auto add_signal = [&](const std::string& name) -> const SampledSignal* {
    const std::vector<double>* values = log.Find(name);
    if (values == nullptr) return nullptr;
    data.signals.push_back(std::make_unique<SampledSignal>(*values));
    return data.signals.back().get();
  };
  setup.states.resize(n);
  for (int i = 0; i < n; ++i) {
    SignalRoute& route = setup.states[i];
    if (keep[i] && std::find(candidates.begin(), candidates.end(), i) != candidates.end()) {
      route.kind = SignalRoute::kSimulated;
      result.simulated_states.push_back(state_names(i));
    } else if (std::isfinite(assumed[i])) {
      route.kind = SignalRoute::kConstant;
      route.constant = assumed[i];
      result.constant_states.push_back(state_names(i) + " = " + FormatNumber(assumed[i]) + " " + model.state(i).unit + " (assumed)");
    } else if (const SampledSignal* s = add_signal(state_names(i))) {
      route.kind = SignalRoute::kLogged;
      route.signal = s;
      if (simulated_rows_depend_on(dep.a, i)) result.logged_states.push_back(state_names(i));
    } else if (simulated_rows_depend_on(dep.a, i)) {
      throw InputError("state '" + state_names(i) + "' enters the dynamics of the simulated states but "
                       "is neither in the log " + log.path + " nor simulated: add it to --simulate, map "
                       "it in the log mapping, or hold it with --assume " + state_names(i) + "=VALUE");
    } else {
      route.kind = SignalRoute::kConstant;
      route.constant = 0.0;
    }
  }
  setup.inputs.resize(m);
  for (int j = 0; j < m; ++j) {
    SignalRoute& route = setup.inputs[j];
    if (const SampledSignal* s = add_signal(input_names(j))) {
      route.kind = SignalRoute::kLogged;
      route.signal = s;
    } else if (simulated_rows_depend_on(dep.b, j)) {
      throw InputError("input '" + input_names(j) + "' drives the simulated states but is not in the log " +
                       log.path + " (map it in the log mapping)");
    } else {
      route.kind = SignalRoute::kConstant;
      route.constant = 0.0;
    }
  }
  setup.exogenous.resize(model.num_exogenous());
  for (int e = 0; e < model.num_exogenous(); ++e) {
    SignalRoute& route = setup.exogenous[e];
    if (const SampledSignal* s = add_signal(model.exogenous_name(e))) {
      route.kind = SignalRoute::kLogged;
      route.signal = s;
      result.notes.push_back(std::string("exogenous signal from the log: ") + model.exogenous_name(e));
    } else {
      route.kind = SignalRoute::kConstant;
      route.constant = model.exogenous_default(e);
    }
  }
  for (size_t l = 0; l < setup.free_parameters.size(); ++l) {
    if (!simulated_rows_depend_on(dep.d, setup.free_parameters[l])) {
      throw InputError("parameter '" + options.free_parameters[l].name + "' does not enter the dynamics of "
                       "the simulated states (" + JoinNames(result.simulated_states) + "): simulate the "
                       "states it acts on (--simulate) or do not estimate it");
    }
  }
  for (const std::string& name : options.delayed_inputs) {
    const int j = FindInputOrThrow(name, "--delays: input");
    if (setup.inputs[j].kind != SignalRoute::kLogged) throw InputError("--delays: input '" + name + "' is not in the log");
    if (!simulated_rows_depend_on(dep.b, j)) {
      throw InputError("--delays: input '" + name + "' does not drive the simulated states");
    }
    if (std::find(setup.delayed_inputs.begin(), setup.delayed_inputs.end(), j) != setup.delayed_inputs.end()) {
      throw InputError("--delays: '" + name + "' is listed twice");
    }
    setup.delayed_inputs.push_back(j);
  }
  for (const std::string& name : options.segment_bias_inputs) {
    const int j = FindInputOrThrow(name, "--segment-input-bias: input");
    if (!simulated_rows_depend_on(dep.b, j)) {
      throw InputError("--segment-input-bias: input '" + name + "' does not drive the simulated states");
    }
    setup.bias_inputs.push_back(j);
  }

  // --- outputs, noise levels, output biases ---------------------------------------------
  for (const int i : output_states) {
    const int position = static_cast<int>(
        std::find(setup.simulated_states.begin(), setup.simulated_states.end(), i) - setup.simulated_states.begin());
    data.outputs.push_back(position);
    data.measured.push_back(log.Find(model.state(i).name));
  }
  const int n_out = static_cast<int>(data.outputs.size());
  data.output_bias_index.assign(n_out, -1);
  int num_output_biases = 0;
  for (const std::string& name : options.output_biases) {
    const int i = FindStateOrThrow(name, "--output-bias: state");
    const auto it = std::find(output_states.begin(), output_states.end(), i);
    if (it == output_states.end()) throw InputError("--output-bias: '" + name + "' is not an output");
    data.output_bias_index[it - output_states.begin()] = num_output_biases++;
  }
  std::vector<char> sigma_fixed(n_out, 0);
  data.sigma.assign(n_out, 0.0);
  for (int o = 0; o < n_out; ++o) {
    // Initial noise level from sample-to-sample differences (noise dominates them in an
    // oversampled signal); refined by the R update after each fit.
    const std::vector<double>& y = *data.measured[o];
    double sum = 0.0, spread = 0.0, mean = 0.0;
    int count = 0;
    for (const auto& [first, length] : runs) {
      for (int k = first + 1; k < first + length; ++k) {
        sum += (y[k] - y[k - 1]) * (y[k] - y[k - 1]);
        mean += y[k];
        ++count;
      }
    }
    mean /= std::max(count, 1);
    for (const auto& [first, length] : runs) {
      for (int k = first + 1; k < first + length; ++k) spread += (y[k] - mean) * (y[k] - mean);
    }
    const double level = std::sqrt(spread / std::max(count, 1));
    data.sigma[o] = std::max({std::sqrt(sum / std::max(count, 1) / 2.0), 1e-3 * level, 1e-9});
  }
  for (const auto& [name, value] : options.noise_std) {
    const int i = FindStateOrThrow(name, "--noise: state");
    const auto it = std::find(output_states.begin(), output_states.end(), i);
    if (it == output_states.end()) throw InputError("--noise: '" + name + "' is not an output");
    if (!(value > 0.0)) throw InputError("--noise: standard deviation of '" + name + "' must be > 0");
    data.sigma[it - output_states.begin()] = value;
    sigma_fixed[it - output_states.begin()] = 1;
  }

  // --- segments and their start values ---------------------------------------------------
  const int length = std::max(2, static_cast<int>(std::lround(options.segment_s / log.dt)));
  const int minimum = std::max(10, length / 4);
  data.segments = MakeSegments(runs, length, minimum, options.continuity_weight > 0.0, &result.warnings, log.dt);
  if (data.segments.empty()) {
    double selected = 0.0;
    for (const auto& r : runs) selected += r.second * log.dt;
    throw InputError(log.path + ": the selected data (" + FormatNumber(selected) + " s) are too short: a segment "
                     "needs at least " + std::to_string(minimum) + " samples (" + FormatNumber(minimum * log.dt) +
                     " s) of valid data");
  }
  int total_samples = 0;
  for (const Segment& s : data.segments) total_samples += s.samples;
  const int unknowns = static_cast<int>(setup.free_parameters.size() + setup.delayed_inputs.size()) +
                       num_output_biases +
                       static_cast<int>(data.segments.size()) * (ns + static_cast<int>(setup.bias_inputs.size()));
  if (total_samples * n_out < 3 * unknowns) {
    throw InputError(log.path + ": too short for the requested unknowns: " + std::to_string(total_samples * n_out) +
                     " residuals for " + std::to_string(unknowns) + " unknowns (parameters, delays, and " +
                     std::to_string(ns) + " initial states per segment); log more data or estimate fewer");
  }
  std::vector<double> x0_guess(n, 0.0);
  for (const auto& [name, value] : options.initial_states) x0_guess[FindStateOrThrow(name, "initial state")] = value;
  for (Segment& s : data.segments) {
    for (const int i : setup.simulated_states) {
      const std::vector<double>* values = log.Find(model.state(i).name);
      s.x0_start.push_back(values != nullptr ? (*values)[s.first] : x0_guess[i]);
    }
    s.bias_start.assign(setup.bias_inputs.size(), 0.0);
    result.segments.push_back({s.first, s.samples, log.time(s.first), log.time(s.first + s.samples - 1)});
  }
  std::vector<double> theta_start;
  for (const int i : setup.free_parameters) theta_start.push_back(setup.parameters[i]);
  data.Allocate(theta_start, std::vector<double>(setup.delayed_inputs.size(), options.initial_delay_s),
                num_output_biases);
  data.defect_scale.assign(ns, 1e-3);
  for (int o = 0; o < n_out; ++o) data.defect_scale[data.outputs[o]] = data.sigma[o];

  // --- the Ceres problem -------------------------------------------------------------------
  SimulationCallback callback(&data);
  ceres::Problem::Options problem_options;
  problem_options.evaluation_callback = &callback;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options.loss, options.loss_scale);

  const int nt = static_cast<int>(data.theta.size()), nd = static_cast<int>(data.delays.size());
  const int nob = static_cast<int>(data.out_bias.size()), nb = static_cast<int>(setup.bias_inputs.size());
  CovarianceProblem covariance_problem;
  covariance_problem.problem = &problem;
  covariance_problem.num_outputs = n_out;
  if (nt > 0) {
    problem.AddParameterBlock(data.theta.data(), nt);
    for (int l = 0; l < nt; ++l) {
      if (std::isfinite(lower[l])) problem.SetParameterLowerBound(data.theta.data(), l, lower[l]);
      if (std::isfinite(upper[l])) problem.SetParameterUpperBound(data.theta.data(), l, upper[l]);
    }
    covariance_problem.reported_blocks.push_back(data.theta.data());
  }
  if (nd > 0) {
    problem.AddParameterBlock(data.delays.data(), nd);
    for (int l = 0; l < nd; ++l) {
      problem.SetParameterLowerBound(data.delays.data(), l, options.delay_lower_s);
      problem.SetParameterUpperBound(data.delays.data(), l, options.delay_upper_s);
    }
    covariance_problem.reported_blocks.push_back(data.delays.data());
  }
  if (nob > 0) {
    problem.AddParameterBlock(data.out_bias.data(), nob);
    covariance_problem.reported_blocks.push_back(data.out_bias.data());
  }
  for (size_t j = 0; j < data.segments.size(); ++j) {
    Segment& s = data.segments[j];
    problem.AddParameterBlock(s.x0.data(), ns);
    std::vector<double*> local{s.x0.data()};
    if (nb > 0) {
      problem.AddParameterBlock(s.bias.data(), nb);
      local.push_back(s.bias.data());
    }
    covariance_problem.segment_blocks.push_back(local);
    covariance_problem.segment_samples.push_back(s.samples);
    for (int k = 0; k < s.samples; ++k) {
      auto* cost = new SampleCost(&data, static_cast<int>(j), k);
      std::vector<double*> blocks;
      if (nt > 0) blocks.push_back(data.theta.data());
      if (nd > 0) blocks.push_back(data.delays.data());
      blocks.push_back(s.x0.data());
      if (nb > 0) blocks.push_back(s.bias.data());
      if (nob > 0) blocks.push_back(data.out_bias.data());
      covariance_problem.sample_blocks.push_back(problem.AddResidualBlock(cost, loss.get(), blocks));
    }
  }
  for (size_t j = 0; j + 1 < data.segments.size(); ++j) {
    if (!data.segments[j].linked) continue;
    std::vector<double*> blocks;
    if (nt > 0) blocks.push_back(data.theta.data());
    if (nd > 0) blocks.push_back(data.delays.data());
    blocks.push_back(data.segments[j].x0.data());
    if (nb > 0) blocks.push_back(data.segments[j].bias.data());
    blocks.push_back(data.segments[j + 1].x0.data());
    covariance_problem.other_blocks.push_back(
        problem.AddResidualBlock(new DefectCost(&data, static_cast<int>(j)), nullptr, blocks));
  }
  std::vector<int> prior_entries;
  for (int l = 0; l < nt; ++l) {
    if (options.free_parameters[l].prior) prior_entries.push_back(l);
  }
  if (!prior_entries.empty()) {
    ceres::Matrix a = ceres::Matrix::Zero(prior_entries.size(), nt);
    ceres::Vector b = ceres::Vector::Zero(nt);
    for (size_t r = 0; r < prior_entries.size(); ++r) {
      const Prior& prior = *options.free_parameters[prior_entries[r]].prior;
      a(r, prior_entries[r]) = 1.0 / prior.std;
      b(prior_entries[r]) = prior.mean;
    }
    covariance_problem.other_blocks.push_back(
        problem.AddResidualBlock(new ceres::NormalPrior(a, b), nullptr, data.theta.data()));
  }

  // --- start point: every segment must simulate; every unknown must act on the outputs -----
  data.SimulateAll(true);
  for (size_t j = 0; j < data.segments.size(); ++j) {
    const Segment& s = data.segments[j];
    if (!s.trajectory.ok) {
      throw NumericalError("the simulation fails at the initial parameters in segment " + std::to_string(j + 1) +
                           " (t = " + FormatNumber(log.time(s.first)) + " to " +
                           FormatNumber(log.time(s.first + s.samples - 1)) + " s): " + s.trajectory.failure +
                           "; shorten --segment or check the --init values");
    }
  }
  {
    std::vector<double> column_norm(nt + nd, 0.0);
    for (const Segment& s : data.segments) {
      for (int k = 0; k < s.samples; ++k) {
        for (int o = 0; o < n_out; ++o) {
          const int row = k * ns + data.outputs[o];
          for (int c = 0; c < nt + nd; ++c) {
            const double v = s.trajectory.sensitivities(row, c) / data.sigma[o];
            column_norm[c] += v * v;
          }
        }
      }
    }
    for (int c = 0; c < nt + nd; ++c) {
      if (column_norm[c] > 0.0) continue;
      const std::string name = c < nt ? options.free_parameters[c].name : "the delay of " + input_names(setup.delayed_inputs[c - nt]);
      throw InputError(log.path + ": no excitation for " + name + ": the outputs (" +
                       JoinNames([&] { std::vector<std::string> v; for (int i : output_states) v.push_back(state_names(i)); return v; }()) +
                       ") do not change with it over the selected data (is the input that drives it constant?); "
                       "excite that channel, select other data, or fix it");
    }
  }

  // --- solve, re-estimating the noise levels -------------------------------------------------
  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-10;
  solver_options.gradient_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-10;
  solver_options.num_threads = 1;  // residual order fixed: bit-for-bit reproducible sums
  solver_options.logging_type = ceres::SILENT;
  const bool has_global = nt + nd + nob > 0;
  if (options.continuity_weight > 0.0) {
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
      solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    } else {
      solver_options.linear_solver_type = ceres::DENSE_QR;
    }
  } else if (has_global) {
    // The initial states are eliminated first (Schur complement): no two of them share a
    // residual block.  A segment's input biases share its residuals, so they stay with
    // the global unknowns in the reduced system.
    solver_options.linear_solver_type = ceres::DENSE_SCHUR;
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (Segment& s : data.segments) {
      ordering->AddElementToGroup(s.x0.data(), 0);
      if (nb > 0) ordering->AddElementToGroup(s.bias.data(), 1);
    }
    if (nt > 0) ordering->AddElementToGroup(data.theta.data(), 1);
    if (nd > 0) ordering->AddElementToGroup(data.delays.data(), 1);
    if (nob > 0) ordering->AddElementToGroup(data.out_bias.data(), 1);
    solver_options.linear_solver_ordering = ordering;
  }
  result.solver.linear_solver = solver_options.linear_solver_type;
  result.solver.num_residuals = problem.NumResiduals();
  result.solver.num_unknowns = unknowns;

  auto normalised_residuals = [&](int o) {
    std::vector<double> r;
    for (const Segment& s : data.segments) {
      for (int k = 0; k < s.samples; ++k) {
        const int b = data.output_bias_index[o];
        r.push_back(((*data.measured[o])[s.first + k] - s.trajectory.states(data.outputs[o], k) -
                     (b >= 0 ? data.out_bias[b] : 0.0)) / data.sigma[o]);
      }
    }
    return r;
  };
  for (int fit = 0; fit <= std::max(0, options.noise_updates); ++fit) {
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    result.solver.fits = fit + 1;
    result.solver.iterations += static_cast<int>(summary.iterations.size()) - 1;
    if (fit == 0) result.solver.initial_cost = summary.initial_cost;
    result.solver.final_cost = summary.final_cost;
    result.solver.termination = summary.termination_type;
    if (summary.termination_type == ceres::FAILURE || !std::isfinite(summary.final_cost)) {
      throw NumericalError("Ceres could not fit the model: " + summary.message);
    }
    if (summary.termination_type == ceres::NO_CONVERGENCE && fit == std::max(0, options.noise_updates)) {
      result.warnings.push_back("the fit stopped at the iteration limit (" + std::to_string(options.max_iterations) +
                                ") before converging: " + summary.message);
    }
    // R update: sigma <- sigma x RMS of the normalised residuals (robust scale under a loss).
    data.SimulateAll(false);
    double largest_change = 0.0;
    std::vector<double> factor(n_out, 1.0);
    for (int o = 0; o < n_out; ++o) {
      if (sigma_fixed[o]) continue;
      const std::vector<double> r = normalised_residuals(o);
      double sum = 0.0;
      for (const double v : r) sum += v * v;
      factor[o] = options.loss == LossKind::kNone ? std::sqrt(sum / r.size()) : RobustScale(r);
      largest_change = std::max(largest_change, std::abs(factor[o] - 1.0));
    }
    if (fit == std::max(0, options.noise_updates) || largest_change < 0.02) break;
    for (int o = 0; o < n_out; ++o) {
      data.sigma[o] *= factor[o];
      data.defect_scale[data.outputs[o]] = data.sigma[o];
    }
  }

  // --- estimates and their uncertainty ------------------------------------------------------
  result.parameters = setup.parameters;
  for (int l = 0; l < nt; ++l) {
    const int index = setup.free_parameters[l];
    result.parameters[index] = data.theta[l];
    Estimate e;
    e.name = model.parameter(index).name;
    e.unit = model.parameter(index).unit;
    e.kind = EstimateKind::kParameter;
    e.initial = setup.parameters[index];
    e.estimate = data.theta[l];
    e.lower = lower[l];
    e.upper = upper[l];
    if (options.free_parameters[l].prior) {
      e.prior = std::make_pair(options.free_parameters[l].prior->mean, options.free_parameters[l].prior->std);
    }
    e.scale = std::abs(e.estimate) > 0.0 ? std::abs(e.estimate) : (std::abs(e.initial) > 0.0 ? std::abs(e.initial) : 1.0);
    result.estimates.push_back(e);
  }
  for (int l = 0; l < nd; ++l) {
    Estimate e;
    e.name = input_names(setup.delayed_inputs[l]);
    e.unit = "s";
    e.kind = EstimateKind::kDelay;
    e.initial = options.initial_delay_s;
    e.estimate = data.delays[l];
    e.lower = options.delay_lower_s;
    e.upper = options.delay_upper_s;
    e.scale = std::max(std::abs(e.estimate), log.dt);
    result.estimates.push_back(e);
  }
  for (int o = 0; o < n_out; ++o) {
    const int b = data.output_bias_index[o];
    if (b < 0) continue;
    Estimate e;
    e.name = state_names(output_states[o]);
    e.unit = model.state(output_states[o]).unit;
    e.kind = EstimateKind::kOutputBias;
    e.estimate = data.out_bias[b];
    e.scale = data.sigma[o];
    result.estimates.push_back(e);
  }
  std::vector<std::string> output_names;
  for (const int i : output_states) output_names.push_back(state_names(i));
  if (options.compute_uncertainty) {
    data.SimulateAll(true);
    result.uncertainty = ComputeUncertainty(covariance_problem, output_names, options.uncertainty, &result.estimates);
    result.warnings.insert(result.warnings.end(), result.uncertainty.warnings.begin(),
                           result.uncertainty.warnings.end());
  }

  // --- fit metrics and the time histories for reports ---------------------------------------
  data.SimulateAll(false);
  result.trace.measured.assign(n_out, {});
  result.trace.simulated.assign(n_out, {});
  for (size_t j = 0; j < data.segments.size(); ++j) {
    const Segment& s = data.segments[j];
    for (int k = 0; k < s.samples; ++k) {
      result.trace.time.push_back(log.time(s.first + k));
      result.trace.segment.push_back(static_cast<int>(j));
      for (int o = 0; o < n_out; ++o) {
        const int b = data.output_bias_index[o];
        result.trace.measured[o].push_back((*data.measured[o])[s.first + k]);
        result.trace.simulated[o].push_back(s.trajectory.states(data.outputs[o], k) + (b >= 0 ? data.out_bias[b] : 0.0));
      }
    }
  }
  for (int o = 0; o < n_out; ++o) {
    OutputFit fit;
    fit.name = output_names[o];
    fit.unit = model.state(output_states[o]).unit;
    fit.noise_std = data.sigma[o];
    const std::vector<double>& y = result.trace.measured[o];
    const std::vector<double>& yhat = result.trace.simulated[o];
    const int count = static_cast<int>(y.size());
    double mean_y = 0.0, mean_e = 0.0;
    for (int k = 0; k < count; ++k) {
      mean_y += y[k];
      mean_e += y[k] - yhat[k];
    }
    mean_y /= count;
    mean_e /= count;
    double var_y = 0.0, var_e = 0.0, sum_e2 = 0.0;
    for (int k = 0; k < count; ++k) {
      const double e = y[k] - yhat[k];
      var_y += (y[k] - mean_y) * (y[k] - mean_y);
      var_e += (e - mean_e) * (e - mean_e);
      sum_e2 += e * e;
    }
    fit.samples = count;
    fit.rms = std::sqrt(sum_e2 / count);
    fit.vaf_percent = var_y > 0.0 ? 100.0 * (1.0 - var_e / var_y) : kNaN;
    if (o < static_cast<int>(result.uncertainty.whiteness.size())) fit.whiteness = result.uncertainty.whiteness[o];
    result.outputs.push_back(fit);
  }
  return result;
}

}  // namespace ident
}  // namespace heli
