// f with its state and input Jacobians (total, through the implicit inflow), computed
// four ways from the same inputs:
//   generated          generated partials + implicit-function theorem (PlantModel)
//   autodiff           ceres::Jet through the templated inflow Newton solve and f
//   central_difference 2 x (17 + 4) evaluations of f with the inflow re-solved
//   generated_no_cse   as generated, with the partials printed without CSE
// Each warm-starts the inflow from the solved value, as a simulation or a controller
// would.  Before timing, each result is checked against the generated one.
//
//   build/bin/heli_bench --benchmark_filter=BM_ModelJacobian --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true  (one line)
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include "generated/helicopter/dynamics_jacobians_no_cse.h"
#include "generated/helicopter/inflow_residual_jacobians_no_cse.h"
#include "runtime/model/parameter_set.h"
#include "runtime/model/plant_model.h"
#include "tests/support/envelope_sampler.h"

namespace heli {
namespace {

struct ModelJacobian {
  StateVector f;
  StateMatrix df_dx;
  StateInputMatrix df_du;
};

// A generic point of forward flight (seeded), the same for every variant.
struct BenchPoint {
  BenchPoint() {
    const ParameterSet set = LoadParameterSet(kDefaultParameterSet);
    testing::EnvelopeSampler sampler(42, set.values);
    point = sampler.Next();
    point.p = set.values;
    point.u(plant::input::kDeltaCol) = 0.45;
    inflow = PlantModel(point.p).SolveInflow(point.x, point.u, point.wind, 3.9);
  }
  testing::EnvelopePoint point;
  double inflow = 0.0;
};

const BenchPoint& Point() {
  static const BenchPoint point;
  return point;
}

ModelJacobian Generated(const PlantModel& model, const testing::EnvelopePoint& pt, double inflow) {
  ModelJacobian J;
  model.Linearize(pt.x, pt.u, pt.wind, &inflow, &J.f, &J.df_dx, &J.df_du);
  return J;
}

constexpr int kNumXU = kNumStates + kNumInputs;
using JetXU = ceres::Jet<double, kNumXU>;

ModelJacobian Autodiff(const testing::EnvelopePoint& pt, double inflow) {
  Eigen::Matrix<JetXU, kNumStates, 1> x;
  Eigen::Matrix<JetXU, kNumInputs, 1> u;
  for (int i = 0; i < kNumStates; ++i) x(i) = JetXU(pt.x(i), i);
  for (int i = 0; i < kNumInputs; ++i) u(i) = JetXU(pt.u(i), kNumStates + i);
  const Eigen::Matrix<JetXU, kNumStates, 1> f =
      SolvedDynamics<JetXU>(x, u, pt.p.cast<JetXU>(), pt.wind.cast<JetXU>(), JetXU(inflow));
  ModelJacobian J;
  for (int r = 0; r < kNumStates; ++r) {
    J.f(r) = f(r).a;
    J.df_dx.row(r) = f(r).v.head<kNumStates>().transpose();
    J.df_du.row(r) = f(r).v.tail<kNumInputs>().transpose();
  }
  return J;
}

ModelJacobian CentralDifference(const testing::EnvelopePoint& pt, double inflow) {
  ModelJacobian J;
  J.f = SolvedDynamics<double>(pt.x, pt.u, pt.p, pt.wind, inflow);
  for (int i = 0; i < kNumXU; ++i) {
    StateVector x_plus = pt.x, x_minus = pt.x;
    InputVector u_plus = pt.u, u_minus = pt.u;
    double& plus = i < kNumStates ? x_plus(i) : u_plus(i - kNumStates);
    double& minus = i < kNumStates ? x_minus(i) : u_minus(i - kNumStates);
    const double h = 1e-6 * std::max(1.0, std::abs(plus));
    plus += h;
    minus -= h;
    const StateVector column = (SolvedDynamics<double>(x_plus, u_plus, pt.p, pt.wind, inflow) -
                                SolvedDynamics<double>(x_minus, u_minus, pt.p, pt.wind, inflow)) /
                               (plus - minus);
    if (i < kNumStates) {
      J.df_dx.col(i) = column;
    } else {
      J.df_du.col(i - kNumStates) = column;
    }
  }
  return J;
}

ModelJacobian GeneratedNoCse(const PlantModel& model, const testing::EnvelopePoint& pt, double inflow) {
  namespace hg = gen::helicopter;
  const double v = model.SolveInflow(pt.x, pt.u, pt.wind, inflow);
  ModelJacobian J;
  StateVector df_dv;
  hg::DynamicsJacobiansNoCse<double>(pt.x, pt.u, pt.p, pt.wind, v, &J.f, &J.df_dx, &J.df_du, &df_dv);
  double dg_dv;
  Eigen::Matrix<double, 1, kNumStates> dg_dx;
  Eigen::Matrix<double, 1, kNumInputs> dg_du;
  hg::InflowResidualJacobiansNoCse<double>(pt.x, pt.u, pt.p, pt.wind, v, &dg_dv, &dg_dx, &dg_du);
  AddInflowSensitivity(df_dv, dg_dv, dg_dx, &J.df_dx);
  AddInflowSensitivity(df_dv, dg_dv, dg_du, &J.df_du);
  return J;
}

// Skips the benchmark with an error if `J` is not the generated result.
bool Agrees(benchmark::State& state, const ModelJacobian& J, double tol) {
  const BenchPoint& bp = Point();
  const ModelJacobian ref = Generated(PlantModel(bp.point.p), bp.point, bp.inflow);
  const double scale = std::max(ref.df_dx.cwiseAbs().maxCoeff(), ref.df_du.cwiseAbs().maxCoeff());
  const double error = std::max({(J.f - ref.f).cwiseAbs().maxCoeff() / ref.f.cwiseAbs().maxCoeff(),
                                 (J.df_dx - ref.df_dx).cwiseAbs().maxCoeff() / scale,
                                 (J.df_du - ref.df_du).cwiseAbs().maxCoeff() / scale});
  if (!(error <= tol)) {
    state.SkipWithError(("result differs from the generated Jacobian: " + std::to_string(error)).c_str());
    return false;
  }
  return true;
}

void BM_ModelJacobianGenerated(benchmark::State& state) {
  const BenchPoint& bp = Point();
  const PlantModel model(bp.point.p);
  for (auto _ : state) benchmark::DoNotOptimize(Generated(model, bp.point, bp.inflow));
}

void BM_ModelJacobianAutodiff(benchmark::State& state) {
  const BenchPoint& bp = Point();
  if (!Agrees(state, Autodiff(bp.point, bp.inflow), 1e-12)) return;
  for (auto _ : state) benchmark::DoNotOptimize(Autodiff(bp.point, bp.inflow));
}

void BM_ModelJacobianCentralDifference(benchmark::State& state) {
  const BenchPoint& bp = Point();
  if (!Agrees(state, CentralDifference(bp.point, bp.inflow), 1e-6)) return;
  for (auto _ : state) benchmark::DoNotOptimize(CentralDifference(bp.point, bp.inflow));
}

void BM_ModelJacobianGeneratedNoCse(benchmark::State& state) {
  const BenchPoint& bp = Point();
  const PlantModel model(bp.point.p);
  if (!Agrees(state, GeneratedNoCse(model, bp.point, bp.inflow), 1e-12)) return;
  for (auto _ : state) benchmark::DoNotOptimize(GeneratedNoCse(model, bp.point, bp.inflow));
}

// f alone, the inflow solved from the warm start: heli.Model.derivative per point
// (bench/python_model_benchmark.py runs both side by side).
void BM_ModelDerivative(benchmark::State& state) {
  const BenchPoint& bp = Point();
  const PlantModel model(bp.point.p);
  for (auto _ : state) {
    double inflow = bp.inflow;
    benchmark::DoNotOptimize(model.Derivative(bp.point.x, bp.point.u, bp.point.wind, &inflow));
  }
}

BENCHMARK(BM_ModelDerivative)->Name("BM_ModelDerivative/generated");
BENCHMARK(BM_ModelJacobianGenerated)->Name("BM_ModelJacobian/generated");
BENCHMARK(BM_ModelJacobianAutodiff)->Name("BM_ModelJacobian/autodiff");
BENCHMARK(BM_ModelJacobianCentralDifference)->Name("BM_ModelJacobian/central_difference");
BENCHMARK(BM_ModelJacobianGeneratedNoCse)->Name("BM_ModelJacobian/generated_no_cse");

}  // namespace
}  // namespace heli
