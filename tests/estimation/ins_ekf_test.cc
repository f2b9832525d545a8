// The INS/GNSS EKF against independent references.
//
// * Generated Jacobians (F, G and every H) against ceres::Jet automatic differentiation
//   and central differences of the error after one step, with the error composition
//   built from Ceres' rotation functions (exact exponential and logarithm), at seeded
//   random points.
// * The nominal prediction against the exact quaternion exponential; the Euler and
//   heading outputs against Eigen's rotations; the covariance reset against a numerical
//   derivative.
// * Consistency over a Monte Carlo of seeded runs on an analytic manoeuvre
//   (tests/support/manoeuvre_truth.h) with the simulated sensors: average NEES and the NIS
//   of each measurement type inside their chi-square 95 % bounds, for the flight library's
//   double and float builds (the float covariance symmetric positive definite at every
//   step, its NEES of position, velocity and attitude that of the double build).
// * Convergence from a 30 degree heading error with GNSS alone; latency handling equal to
//   fusing in time order; gating, invalid and bad input.
#include "runtime/estimation/ins_ekf.h"

#include <ceres/jet.h>
#include <ceres/rotation.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <variant>
#include <vector>

#include "flight/estimation/ins_ekf.h"
#include "generated/ins_ekf/baro_altitude.h"
#include "generated/ins_ekf/euler_angles.h"
#include "generated/ins_ekf/gnss_position.h"
#include "generated/ins_ekf/gnss_velocity.h"
#include "generated/ins_ekf/heading.h"
#include "generated/ins_ekf/predict.h"
#include "generated/ins_ekf/propagate_covariance.h"
#include "generated/ins_ekf/quaternion_from_euler.h"
#include "runtime/common/errors.h"
#include "runtime/estimation/flight_samples.h"
#include "runtime/estimation/sensors.h"
#include "runtime/scenario/sensor_files.h"
#include "runtime/simulation/reference_trajectory.h"
#include "tests/support/manoeuvre_truth.h"
#include "tests/support/matrix_compare.h"
#include "tests/support/sanitizer_build.h"

namespace heli {
namespace {

namespace st = ekf::state;
namespace es = ekf::error_state;
namespace ps = plant::state;
using testing::ColumnRelativeNear;

constexpr double kGravity = 9.80665;
constexpr int kPoints = 100;
constexpr double kAutodiffTolerance = 1e-10;
constexpr double kCentralDifferenceTolerance = 1e-6;

template <typename T>
using State = Eigen::Matrix<T, kEkfStates, 1>;
template <typename T>
using Error = Eigen::Matrix<T, kEkfErrorStates, 1>;
using ImuInput = Eigen::Matrix<double, 6, 1>;

struct Point {
  EkfStateVector x;
  ImuInput u;
  double dt;
};

std::vector<Point> RandomPoints(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::normal_distribution<double> normal;
  std::vector<Point> points;
  for (int k = 0; k < kPoints; ++k) {
    Point pt;
    Eigen::Vector4d q(normal(rng), normal(rng), normal(rng), normal(rng));
    q.normalize();
    for (int i = 0; i < 3; ++i) {
      pt.x(st::kNorth + i) = 20.0 * uniform(rng);
      pt.x(st::kVNorth + i) = 10.0 * uniform(rng);
      pt.x(st::kGyroBiasX + i) = 0.05 * uniform(rng);
      pt.x(st::kAccelBiasX + i) = 0.5 * uniform(rng);
      pt.u(i) = 3.0 * uniform(rng);
      pt.u(3 + i) = 20.0 * uniform(rng);
    }
    pt.x.segment<4>(st::kQW) = q;
    pt.x(st::kBaroBias) = 5.0 * uniform(rng);
    pt.dt = 0.011 + 0.009 * uniform(rng);  // 2 ms to 20 ms
    points.push_back(pt);
  }
  return points;
}

Eigen::Matrix<double, 1, 1> Gravity() { return Eigen::Matrix<double, 1, 1>(kGravity); }

// x (+) dx with the exact exponential: q_true = exp(d_theta) (x) q.
template <typename T>
State<T> Inject(const EkfStateVector& x, const Error<T>& dx) {
  State<T> out = x.cast<T>();
  out.template segment<6>(st::kNorth) += dx.template segment<6>(es::kDNorth);
  T dq[4], q[4], product[4];
  ceres::AngleAxisToQuaternion(dx.template segment<3>(es::kDAngleNorth).data(), dq);
  for (int i = 0; i < 4; ++i) q[i] = T(x(st::kQW + i));
  ceres::QuaternionProduct(dq, q, product);
  for (int i = 0; i < 4; ++i) out(st::kQW + i) = product[i];
  out.template segment<7>(st::kGyroBiasX) += dx.template segment<7>(es::kDGyroBiasX);
  return out;
}

// a (-) b with the exact logarithm: d_theta = log(q_a (x) conj(q_b)) (scale-invariant).
template <typename T>
Error<T> Difference(const State<T>& a, const EkfStateVector& b) {
  Error<T> out;
  out.template segment<6>(es::kDNorth) = a.template segment<6>(st::kNorth) - b.segment<6>(st::kNorth).cast<T>();
  T qa[4], qb[4], product[4], angle[3];
  for (int i = 0; i < 4; ++i) qa[i] = a(st::kQW + i);
  qb[0] = T(b(st::kQW));
  for (int i = 1; i < 4; ++i) qb[i] = T(-b(st::kQW + i));
  ceres::QuaternionProduct(qa, qb, product);
  ceres::QuaternionToAngleAxis(product, angle);
  for (int i = 0; i < 3; ++i) out(es::kDAngleNorth + i) = angle[i];
  out.template segment<7>(es::kDGyroBiasX) =
      a.template segment<7>(st::kGyroBiasX) - b.segment<7>(st::kGyroBiasX).cast<T>();
  return out;
}

EkfStateVector NominalNext(const Point& pt) {
  EkfStateVector next;
  ekf::Predict<double>(pt.x, pt.u, pt.dt, Gravity(), &next);
  return next;
}

// The error after one step as a function of z = [dx, n]: the process noise corrupts the
// IMU input (measured = true + n) and adds to the biases.
constexpr int kNumZ = kEkfErrorStates + kEkfNoise;
template <typename T>
Error<T> ErrorAfterStep(const Point& pt, const EkfStateVector& nominal_next, const Eigen::Matrix<T, kNumZ, 1>& z) {
  const State<T> x_true = Inject<T>(pt.x, z.template head<kEkfErrorStates>());
  const Eigen::Matrix<T, kEkfNoise, 1> n = z.template tail<kEkfNoise>();
  const Eigen::Matrix<T, 6, 1> u_true = pt.u.cast<T>() - n.template head<6>();
  State<T> next;
  ekf::Predict<T>(x_true, u_true, T(pt.dt), Gravity().cast<T>(), &next);
  next.template segment<7>(st::kGyroBiasX) += n.template tail<7>();
  return Difference<T>(next, nominal_next);
}

using StepJacobian = Eigen::Matrix<double, kEkfErrorStates, kNumZ>;

StepJacobian GeneratedStepJacobian(const Point& pt) {
  Eigen::Matrix<double, kEkfErrorStates, kEkfErrorStates> F;
  Eigen::Matrix<double, kEkfErrorStates, kEkfNoise> G;
  ekf::Predict<double>(pt.x, pt.u, pt.dt, Gravity(), nullptr, &F, &G);
  StepJacobian J;
  J << F, G;
  return J;
}

StepJacobian AutodiffStepJacobian(const Point& pt) {
  using Jet = ceres::Jet<double, kNumZ>;
  Eigen::Matrix<Jet, kNumZ, 1> z;
  for (int i = 0; i < kNumZ; ++i) z(i) = Jet(0.0, i);
  const Error<Jet> e = ErrorAfterStep<Jet>(pt, NominalNext(pt), z);
  StepJacobian J;
  for (int r = 0; r < kEkfErrorStates; ++r) J.row(r) = e(r).v.transpose();
  return J;
}

StepJacobian CentralDifferenceStepJacobian(const Point& pt) {
  const EkfStateVector nominal = NominalNext(pt);
  StepJacobian J;
  const double h = 1e-5;
  for (int i = 0; i < kNumZ; ++i) {
    Eigen::Matrix<double, kNumZ, 1> plus = Eigen::Matrix<double, kNumZ, 1>::Zero(), minus = plus;
    plus(i) = h;
    minus(i) = -h;
    J.col(i) = (ErrorAfterStep<double>(pt, nominal, plus) - ErrorAfterStep<double>(pt, nominal, minus)) / (2.0 * h);
  }
  return J;
}

TEST(InsEkfJacobiansTest, TransitionAndNoiseJacobiansMatchAutodiffAndCentralDifferences) {
  for (const Point& pt : RandomPoints(20261216)) {
    const StepJacobian generated = GeneratedStepJacobian(pt);
    EXPECT_TRUE(ColumnRelativeNear(generated, AutodiffStepJacobian(pt), kAutodiffTolerance));
    EXPECT_TRUE(ColumnRelativeNear(generated, CentralDifferenceStepJacobian(pt), kCentralDifferenceTolerance));
  }
}

TEST(InsEkfJacobiansTest, SparseCovariancePropagationEqualsDenseProducts) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> normal;
  for (const Point& pt : RandomPoints(31)) {
    Eigen::Matrix<double, kEkfErrorStates, kEkfErrorStates> F;
    Eigen::Matrix<double, kEkfErrorStates, kEkfNoise> G;
    ekf::Predict<double>(pt.x, pt.u, pt.dt, Gravity(), nullptr, &F, &G);
    Eigen::Matrix<double, kEkfErrorStates, kEkfErrorStates> A;
    for (int i = 0; i < A.size(); ++i) A.data()[i] = normal(rng);
    const EkfCovariance P = A * A.transpose();
    Eigen::Matrix<double, kEkfNoise, 1> q;
    for (int i = 0; i < kEkfNoise; ++i) q(i) = std::exp(normal(rng));
    const EkfCovariance dense = F * P * F.transpose() + G * q.asDiagonal() * G.transpose();
    Eigen::Matrix<double, kEkfErrorStates * kEkfErrorStates, 1> f, p;
    Eigen::Matrix<double, kEkfErrorStates * kEkfNoise, 1> g;
    f = Eigen::Map<const decltype(f)>(F.data());
    g = Eigen::Map<const decltype(g)>(G.data());
    p = Eigen::Map<const decltype(p)>(P.data());
    const EkfCovariance sparse = ekf::PropagateCovariance<double>(f, g, p, q, pt.dt);
    EXPECT_LT((sparse - dense).cwiseAbs().maxCoeff(), 1e-12 * dense.cwiseAbs().maxCoeff());
  }
}

// Stacked measurements: GNSS position (3), velocity (3), baro (1), heading (1).
constexpr int kNumH = 8;
template <typename T>
Eigen::Matrix<T, kNumH, 1> Measurements(const State<T>& x) {
  Eigen::Matrix<T, 3, 1> position, velocity;
  T baro, heading;
  ekf::GnssPosition<T>(x, &position);
  ekf::GnssVelocity<T>(x, &velocity);
  ekf::BaroAltitude<T>(x, &baro);
  ekf::Heading<T>(x, &heading);
  Eigen::Matrix<T, kNumH, 1> out;
  out << position, velocity, baro, heading;
  return out;
}

using MeasurementJacobian = Eigen::Matrix<double, kNumH, kEkfErrorStates>;

MeasurementJacobian GeneratedMeasurementJacobian(const EkfStateVector& x) {
  Eigen::Matrix<double, 3, kEkfErrorStates> Hp, Hv;
  Eigen::Matrix<double, 1, kEkfErrorStates> Hb, Hh;
  ekf::GnssPosition<double>(x, nullptr, &Hp);
  ekf::GnssVelocity<double>(x, nullptr, &Hv);
  ekf::BaroAltitude<double>(x, nullptr, &Hb);
  ekf::Heading<double>(x, nullptr, &Hh);
  MeasurementJacobian H;
  H << Hp, Hv, Hb, Hh;
  return H;
}

TEST(InsEkfJacobiansTest, MeasurementJacobiansMatchAutodiffAndCentralDifferences) {
  using Jet = ceres::Jet<double, kEkfErrorStates>;
  for (const Point& pt : RandomPoints(77)) {
    Error<Jet> dx;
    for (int i = 0; i < kEkfErrorStates; ++i) dx(i) = Jet(0.0, i);
    const Eigen::Matrix<Jet, kNumH, 1> h = Measurements<Jet>(Inject<Jet>(pt.x, dx));
    MeasurementJacobian autodiff, central;
    for (int r = 0; r < kNumH; ++r) autodiff.row(r) = h(r).v.transpose();
    for (int i = 0; i < kEkfErrorStates; ++i) {
      Error<double> plus = Error<double>::Zero(), minus = plus;
      plus(i) = 1e-6;
      minus(i) = -1e-6;
      Eigen::Matrix<double, kNumH, 1> d =
          Measurements<double>(Inject<double>(pt.x, plus)) - Measurements<double>(Inject<double>(pt.x, minus));
      d(7) = WrapAngle(d(7));
      central.col(i) = d / 2e-6;
    }
    const MeasurementJacobian generated = GeneratedMeasurementJacobian(pt.x);
    EXPECT_TRUE(ColumnRelativeNear(generated, autodiff, kAutodiffTolerance));
    EXPECT_TRUE(ColumnRelativeNear(generated, central, kCentralDifferenceTolerance));
  }
}

TEST(InsEkfJacobiansTest, EulerJacobianMatchesAutodiff) {
  using Jet = ceres::Jet<double, 3>;
  for (const Point& pt : RandomPoints(5)) {
    Error<Jet> dx = Error<Jet>::Zero();
    for (int i = 0; i < 3; ++i) dx(es::kDAngleNorth + i) = Jet(0.0, i);
    const State<Jet> x = Inject<Jet>(pt.x, dx);
    Eigen::Matrix<Jet, 3, 1> euler;
    ekf::EulerAngles<Jet>(x.segment<4>(st::kQW), &euler);
    Eigen::Matrix3d autodiff, generated;
    for (int r = 0; r < 3; ++r) autodiff.row(r) = euler(r).v.transpose();
    Eigen::Vector3d unused;
    ekf::EulerAngles<double>(pt.x.segment<4>(st::kQW), &unused, &generated);
    EXPECT_TRUE(ColumnRelativeNear(generated, autodiff, kAutodiffTolerance));
  }
}

TEST(InsEkfModelTest, PredictionMatchesTheExactQuaternionExponential) {
  for (const Point& pt : RandomPoints(11)) {
    const EkfStateVector next = NominalNext(pt);
    const Eigen::Vector3d theta = (pt.u.head<3>() - pt.x.segment<3>(st::kGyroBiasX)) * pt.dt;
    double dq[4], q[4], expected[4];
    ceres::AngleAxisToQuaternion(theta.data(), dq);
    for (int i = 0; i < 4; ++i) q[i] = pt.x(st::kQW + i);
    ceres::QuaternionProduct(q, dq, expected);
    // The series' truncation error, |theta|^6 / 46080 (derivation/models/ins_ekf.py).
    const double bound = 1.1 * std::pow(theta.norm(), 6) / 46080.0 + 1e-15;
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(next(st::kQW + i), expected[i], bound) << "|theta| " << theta.norm();
    // Velocity: trapezoid of the specific force rotated at the two ends, plus gravity.
    const auto rotation = [](const double* w) { return Eigen::Quaterniond(w[0], w[1], w[2], w[3]).toRotationMatrix(); };
    const Eigen::Vector3d f = pt.u.tail<3>() - pt.x.segment<3>(st::kAccelBiasX);
    const Eigen::Vector3d v = pt.x.segment<3>(st::kVNorth);
    const Eigen::Vector3d v_next =
        v + 0.5 * (rotation(q) + rotation(expected)) * f * pt.dt + Eigen::Vector3d(0, 0, kGravity) * pt.dt;
    EXPECT_LT((next.segment<3>(st::kVNorth) - v_next).norm(), 1e-11);
    EXPECT_LT((next.segment<3>(st::kNorth) - (pt.x.segment<3>(st::kNorth) + 0.5 * (v + v_next) * pt.dt)).norm(), 1e-11);
  }
}

TEST(InsEkfModelTest, EulerAnglesAndHeadingMatchEigenRotations) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d euler(1.2 * uniform(rng), 1.4 * uniform(rng), 3.1 * uniform(rng));
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(euler(2), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(euler(1), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(euler(0), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Eigen::Vector4d q = ekf::QuaternionFromEuler(euler);
    EXPECT_LT((Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix() - R).norm(), 1e-14);
    Eigen::Vector3d back;
    ekf::EulerAngles<double>(q, &back);
    EXPECT_LT((back - euler).norm(), 1e-12);
    EkfStateVector x = EkfStateVector::Zero();
    x.segment<4>(st::kQW) = q;
    double heading;
    ekf::Heading<double>(x, &heading);
    EXPECT_NEAR(heading, std::atan2(R(1, 0), R(0, 0)), 1e-14);
  }
}

TEST(InsEkfModelTest, AttitudeResetJacobianMatchesNumericalDerivative) {
  // e' = log(exp(e) exp(-d)) after injecting d; derivative at the posterior mean e = d.
  std::mt19937_64 rng(9);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d d = 0.02 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    auto reset = [&](const Eigen::Vector3d& e) {
      double qe[4], qd[4], product[4], out[3];
      const Eigen::Vector3d minus_d = -d;
      ceres::AngleAxisToQuaternion(e.data(), qe);
      ceres::AngleAxisToQuaternion(minus_d.data(), qd);
      ceres::QuaternionProduct(qe, qd, product);
      ceres::QuaternionToAngleAxis(product, out);
      return Eigen::Vector3d(out[0], out[1], out[2]);
    };
    Eigen::Matrix3d numerical;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      step(i) = 1e-6;
      numerical.col(i) = (reset(d + step) - reset(d - step)) / 2e-6;
    }
    const Eigen::Matrix3d J = InsEkf::AttitudeResetJacobian(d);
    // First order: the remainder is O(|d|^2), far below the first-order term |d| / 2.
    EXPECT_LT((J - numerical).norm(), 0.5 * d.squaredNorm() + 1e-9);
    EXPECT_GT((Eigen::Matrix3d::Identity() - numerical).norm(), 0.3 * d.norm());
  }
}

// ---------------------------------------------------------------------------------------
// Filter runs on the analytic manoeuvre
// ---------------------------------------------------------------------------------------

// Chi-square quantile (Wilson-Hilferty; relative error below 1e-3 for k >= 10).
double ChiSquareQuantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}
constexpr double kZ975 = 1.959964;

Eigen::Quaterniond TrueAttitude(const StateVector& x) {
  return Eigen::AngleAxisd(x(ps::kYaw), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(x(ps::kPitch), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(x(ps::kRoll), Eigen::Vector3d::UnitX());
}

// true (-) estimate.
Error<double> TrueError(const StateVector& truth, const SensorSuite& sensors, const EkfStateVector& x) {
  Error<double> e;
  e.segment<3>(es::kDNorth) = truth.segment<3>(ps::kNorth) - x.segment<3>(st::kNorth);
  e.segment<3>(es::kDVNorth) = truth.segment<3>(ps::kVNorth) - x.segment<3>(st::kVNorth);
  const Eigen::Quaterniond q_hat(x(st::kQW), x(st::kQX), x(st::kQY), x(st::kQZ));
  const Eigen::AngleAxisd rotation(TrueAttitude(truth) * q_hat.conjugate());
  e.segment<3>(es::kDAngleNorth) = rotation.angle() * rotation.axis();
  e.segment<3>(es::kDGyroBiasX) = sensors.gyro_bias_rad_s() - x.segment<3>(st::kGyroBiasX);
  e.segment<3>(es::kDAccelBiasX) = sensors.accel_bias_mps2() - x.segment<3>(st::kAccelBiasX);
  e(es::kDBaroBias) = sensors.options().baro.bias_m - x(st::kBaroBias);
  return e;
}

double Nees(const Error<double>& e, const EkfCovariance& P) { return e.dot(P.llt().solve(e)); }

// The typical sensors, with biases drawn from the filter's initial uncertainty (so that
// the truth is a sample of what the filter assumes), no scale-factor or heading bias
// (the filter does not model them).
SensorOptions MonteCarloSensors(std::uint32_t seed, std::mt19937_64* rng, const InsEkfOptions& filter) {
  SensorOptions o = LoadSensorOptionsFile(TypicalSensorSetPath());
  o.seed = seed;
  std::normal_distribution<double> normal;
  for (int i = 0; i < 3; ++i) {
    o.imu.gyro_bias_rad_s(i) = filter.initial_gyro_bias_std_rad_s * normal(*rng);
    o.imu.accel_bias_mps2(i) = filter.initial_accel_bias_std_mps2 * normal(*rng);
  }
  o.baro.bias_m = filter.initial_baro_bias_std_m * normal(*rng);
  o.imu.gyro_scale_factor_error.setZero();
  o.imu.accel_scale_factor_error.setZero();
  o.heading.bias_rad = 0.0;
  return o;
}

// The truth at t = 0 minus an error drawn from P0; biases start at zero (their true
// values were drawn by MonteCarloSensors).
InsEkfInitialState PerturbedStart(const StateVector& truth, const EkfCovariance& P0, std::mt19937_64* rng) {
  std::normal_distribution<double> normal;
  Error<double> e;
  for (int i = 0; i < kEkfErrorStates; ++i) e(i) = std::sqrt(P0(i, i)) * normal(*rng);
  InsEkfInitialState init;
  init.position_ned_m = truth.segment<3>(ps::kNorth) - e.segment<3>(es::kDNorth);
  init.velocity_ned_mps = truth.segment<3>(ps::kVNorth) - e.segment<3>(es::kDVNorth);
  const Eigen::Vector3d d_theta = e.segment<3>(es::kDAngleNorth);
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(Eigen::AngleAxisd(d_theta.norm(), d_theta.normalized())).conjugate() * TrueAttitude(truth);
  ekf::EulerAngles<double>(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()), &init.euler_rad);
  init.covariance = P0;
  return init;
}

struct RunStatistics {
  std::vector<double> nees;      // at every check time
  std::vector<double> nees_pva;  // ... of position, velocity and attitude (n = 9)
  std::vector<double> nis[4];    // per AidingKind, every update (accepted or gated)
  std::vector<double> yaw_error_rad;
  int rejected = 0;
  int not_positive_definite = 0;  // steps whose covariance failed a Cholesky factorisation
  double max_asymmetry = 0.0;     // max |P - P^T| / max |P| over the checks
};

// One measurement into the flight library's filter in `Scalar`.
template <typename Scalar>
void Process(const Measurement& m, flight::InsEkf<Scalar>* filter, std::vector<InnovationReport>* reports) {
  flight::InnovationReports<Scalar> out;
  const flight::Status status = ProcessMeasurement(m, filter, &out);
  ASSERT_TRUE(flight::Ok(status)) << flight::StatusName(status);
  for (int i = 0; i < out.size; ++i) {
    InnovationReport r;
    r.kind = out.items[i].kind;
    r.status = out.items[i].status;
    r.nis = out.items[i].nis;
    reports->push_back(r);
  }
}

template <typename Scalar>
flight::EkfInitialState<Scalar> CastInitial(const InsEkfInitialState& i) {
  flight::EkfInitialState<Scalar> s;
  s.time_s = i.time_s;
  s.position_ned_m = i.position_ned_m.cast<Scalar>();
  s.velocity_ned_mps = i.velocity_ned_mps.cast<Scalar>();
  s.euler_rad = i.euler_rad.cast<Scalar>();
  s.gyro_bias_rad_s = i.gyro_bias_rad_s.cast<Scalar>();
  s.accel_bias_mps2 = i.accel_bias_mps2.cast<Scalar>();
  s.baro_bias_m = Scalar(i.baro_bias_m);
  s.covariance = i.covariance.cast<Scalar>();
  return s;
}

// The flight library's filter in `Scalar` over the manoeuvre (checked in double).
template <typename Scalar>
RunStatistics Fly(const SensorOptions& sensor_options, const InsEkfOptions& filter_options,
                  const InsEkfInitialState& init, double duration_s, double check_period_s) {
  const testing::ManoeuvreTruth flight;
  SensorSuite sensors(sensor_options, kGravity);
  const auto filter = std::make_unique<flight::InsEkf<Scalar>>(filter_options);
  EXPECT_TRUE(flight::Ok(filter->Initialize(CastInitial<Scalar>(init))));
  RunStatistics stats;
  std::vector<Measurement> measurements;
  std::vector<InnovationReport> reports;
  const int steps = static_cast<int>(std::lround(duration_s * 100.0));
  const int check_every = static_cast<int>(std::lround(check_period_s * 100.0));
  for (int k = 0; k <= steps; ++k) {
    const double t = k / 100.0;
    const testing::TruthSample truth = flight.At(t);
    measurements.clear();
    reports.clear();
    sensors.Sample(t, truth.x, truth.x_dot, &measurements);
    for (const Measurement& m : measurements) Process(m, filter.get(), &reports);
    if (filter->covariance().llt().info() != Eigen::Success) ++stats.not_positive_definite;
    for (const InnovationReport& r : reports) {
      if (r.status == UpdateStatus::kAccepted || r.status == UpdateStatus::kRejectedByGate) {
        stats.nis[static_cast<int>(r.kind)].push_back(r.nis);
      }
      stats.rejected += r.status != UpdateStatus::kAccepted;
    }
    if (k % check_every == 0) {
      const EkfCovariance P = filter->covariance().template cast<double>();
      const Error<double> e = TrueError(truth.x, sensors, filter->state().template cast<double>());
      stats.nees.push_back(Nees(e, P));
      const Eigen::Matrix<double, 9, 1> pva = e.head<9>();
      stats.nees_pva.push_back(pva.dot(P.topLeftCorner<9, 9>().llt().solve(pva)));
      stats.max_asymmetry =
          std::max(stats.max_asymmetry, (P - P.transpose()).cwiseAbs().maxCoeff() / P.cwiseAbs().maxCoeff());
      stats.yaw_error_rad.push_back(WrapAngle(double(filter->Estimate().euler_rad(2)) - truth.x(ps::kYaw)));
    }
  }
  return stats;
}

// The Monte Carlo of the flight library's filter in `Scalar`: the ensemble averages of the
// NEES (all 16 error states, and position-velocity-attitude alone) at each check time.
struct MonteCarloResult {
  std::vector<double> nees, nees_pva;  // ensemble averages, per check time
  int not_positive_definite = 0;
  double max_asymmetry = 0.0;
};

// 24 runs of 60 s.  The sanitizer build, where the filter runs about 200 times slower, flies
// 6 runs of 30 s: the same checks, against the bounds of its own ensemble (chi-square of
// 6 n degrees), with less power.
constexpr int kRuns = testing::kSanitizerBuild ? 6 : 24;
constexpr double kMonteCarloDuration_s = testing::kSanitizerBuild ? 30.0 : 60.0;

template <typename Scalar>
MonteCarloResult MonteCarloNees(bool check_nis) {
  const testing::ManoeuvreTruth flight;
  std::vector<std::vector<double>> nees_runs, pva_runs;
  std::vector<double> nis[4];
  int rejected = 0;
  MonteCarloResult result;
  for (int run = 0; run < kRuns; ++run) {
    std::mt19937_64 rng(5000 + run);
    const InsEkfOptions base = EstimatorOptionsFor(LoadSensorOptionsFile(TypicalSensorSetPath()), kGravity);
    const SensorOptions sensors = MonteCarloSensors(100 + run, &rng, base);
    const InsEkfOptions options = EstimatorOptionsFor(sensors, kGravity);
    const Eigen::Vector3d position_std(2.12, 2.12, 4.0), velocity_std(0.07, 0.07, 0.1);
    const EkfCovariance P0 = InitialCovariance(options, position_std, velocity_std, 0.05, 0.1);
    const RunStatistics stats =
        Fly<Scalar>(sensors, options, PerturbedStart(flight.At(0.0).x, P0, &rng), kMonteCarloDuration_s, 0.5);
    nees_runs.push_back(stats.nees);
    pva_runs.push_back(stats.nees_pva);
    result.not_positive_definite += stats.not_positive_definite;
    result.max_asymmetry = std::max(result.max_asymmetry, stats.max_asymmetry);
    for (int i = 0; i < 4; ++i) nis[i].insert(nis[i].end(), stats.nis[i].begin(), stats.nis[i].end());
    rejected += stats.rejected;
  }
  // NEES: the ensemble average at each check time against the chi-square(M n) / M
  // bounds; and its average over the run.
  const double n = kEkfErrorStates;
  const double lower = ChiSquareQuantile(kRuns * n, -kZ975) / kRuns;
  const double upper = ChiSquareQuantile(kRuns * n, kZ975) / kRuns;
  const size_t times = nees_runs[0].size();
  int inside = 0;
  double nees_sum = 0.0;
  for (size_t k = 0; k < times; ++k) {
    double average = 0.0, pva = 0.0;
    for (int run = 0; run < kRuns; ++run) average += nees_runs[run][k] / kRuns;
    for (int run = 0; run < kRuns; ++run) pva += pva_runs[run][k] / kRuns;
    result.nees.push_back(average);
    result.nees_pva.push_back(pva);
    inside += average >= lower && average <= upper;
    nees_sum += average;
  }
  const double nees_average = nees_sum / times;
  const double inside_fraction = static_cast<double>(inside) / times;
  std::printf(
      "NEES (n = 16, %d runs, %zu times): average %.3f, 95%% bounds of an ensemble average [%.3f, %.3f], "
      "inside at %.1f %% of the times\n",
      kRuns, times, nees_average, lower, upper, 100.0 * inside_fraction);
  EXPECT_GT(nees_average, lower);
  EXPECT_LT(nees_average, upper);
  EXPECT_GE(inside_fraction, 0.90);
  if (!check_nis) return result;
  // NIS of each measurement type, averaged over every update of every run (innovations
  // of a consistent filter are white, so the sum is chi-square with K m degrees).
  const int sizes[4] = {3, 3, 1, 1};
  for (int i = 0; i < 4; ++i) {
    const double K = nis[i].size();
    double sum = 0.0;
    for (double v : nis[i]) sum += v;
    const double m = sizes[i];
    const double lo = ChiSquareQuantile(K * m, -kZ975) / K, hi = ChiSquareQuantile(K * m, kZ975) / K;
    std::printf("NIS %-14s (m = %d, %6.0f updates): average %.4f, 95%% bounds [%.4f, %.4f]\n",
                AidingName(static_cast<AidingKind>(i)), sizes[i], K, sum / K, lo, hi);
    EXPECT_GT(sum / K, lo) << AidingName(static_cast<AidingKind>(i));
    EXPECT_LT(sum / K, hi) << AidingName(static_cast<AidingKind>(i));
  }
  std::printf("rejected updates: %d\n", rejected);
  return result;
}

TEST(InsEkfConsistencyTest, MonteCarloNeesAndNisInsideChiSquareBounds) { MonteCarloNees<double>(true); }

TEST(InsEkfConsistencyTest, FloatBuildStaysConsistent) {
  // The float build on the same runs: NEES inside the same bounds, the covariance
  // positive definite (Cholesky) after every step and symmetric, and the NEES of
  // position, velocity and attitude that of the double build within 5 % on average.
  const MonteCarloResult f = MonteCarloNees<float>(false);
  const MonteCarloResult d = MonteCarloNees<double>(false);
  EXPECT_EQ(f.not_positive_definite, 0);
  EXPECT_LT(f.max_asymmetry, 1e-6);
  EXPECT_EQ(d.max_asymmetry, 0.0);
  double ratio = 0.0, worst = 0.0;
  for (size_t k = 0; k < f.nees_pva.size(); ++k) {
    ratio += f.nees_pva[k] / d.nees_pva[k] / f.nees_pva.size();
    worst = std::max(worst, std::abs(f.nees_pva[k] / d.nees_pva[k] - 1.0));
  }
  const double pva_lower = ChiSquareQuantile(kRuns * 9.0, -kZ975) / kRuns;
  const double pva_upper = ChiSquareQuantile(kRuns * 9.0, kZ975) / kRuns;
  double average = 0.0;
  for (double v : f.nees_pva) average += v / f.nees_pva.size();
  std::printf(
      "float NEES of position, velocity, attitude (n = 9): average %.3f, bounds [%.3f, %.3f]; "
      "float / double %.4f on average, at worst %.2f %% off; max asymmetry %.2e\n",
      average, pva_lower, pva_upper, ratio, 100.0 * worst, f.max_asymmetry);
  EXPECT_GT(average, pva_lower);
  EXPECT_LT(average, pva_upper);
  EXPECT_NEAR(ratio, 1.0, 0.05);
}

TEST(InsEkfConvergenceTest, HeadingConvergesFrom30DegreesWithGnssAlone) {
  // No heading sensor: yaw is observable only through the GNSS velocity while the
  // helicopter accelerates horizontally (up to 1.5 m/s^2 here).  Typical sensors as
  // shipped (biases, scale factors), a 30 degree initial heading error and a 0.6 rad
  // (34 degree) initial sigma; 5 seeds.  Bounds: below 3 degrees from 15 s on, below
  // 2 degrees from 25 s on.
  const double deg = M_PI / 180.0;
  const testing::ManoeuvreTruth flight;
  double worst_3 = 0.0, worst_2 = 0.0, worst_after_15 = 0.0, worst_after_25 = 0.0;
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    SensorOptions sensors = LoadSensorOptionsFile(TypicalSensorSetPath());
    sensors.seed = seed;
    sensors.heading.enabled = false;
    const InsEkfOptions options = EstimatorOptionsFor(sensors, kGravity);
    InsEkfInitialState init;
    const StateVector x0 = flight.At(0.0).x;
    init.position_ned_m = x0.segment<3>(ps::kNorth);
    init.velocity_ned_mps = x0.segment<3>(ps::kVNorth);
    init.euler_rad = x0.segment<3>(ps::kRoll) + Eigen::Vector3d(0.0, 0.0, 30.0 * deg);
    init.covariance =
        InitialCovariance(options, Eigen::Vector3d(2.12, 2.12, 4.0), Eigen::Vector3d(0.07, 0.07, 0.1), 0.05, 0.6);
    const RunStatistics stats = Fly<double>(sensors, options, init, 60.0, 0.1);
    for (size_t k = 0; k < stats.yaw_error_rad.size(); ++k) {
      const double t = 0.1 * k, error = std::abs(stats.yaw_error_rad[k]);
      if (error >= 3.0 * deg) worst_3 = std::max(worst_3, t);
      if (error >= 2.0 * deg) worst_2 = std::max(worst_2, t);
      if (t >= 15.0) worst_after_15 = std::max(worst_after_15, error);
      if (t >= 25.0) worst_after_25 = std::max(worst_after_25, error);
    }
  }
  std::printf(
      "heading from a 30 deg error, GNSS alone (5 seeds): last above 3 deg at %.1f s, above 2 deg at %.1f s; "
      "largest error after 15 s %.2f deg, after 25 s %.2f deg\n",
      worst_3, worst_2, worst_after_15 / deg, worst_after_25 / deg);
  EXPECT_LT(worst_after_15, 3.0 * deg);
  EXPECT_LT(worst_after_25, 2.0 * deg);
}

// Every call's measurements of the typical sensors on the manoeuvre.
std::vector<std::vector<Measurement>> Record(const SensorOptions& options, double duration_s) {
  const testing::ManoeuvreTruth flight;
  SensorSuite sensors(options, kGravity);
  std::vector<std::vector<Measurement>> calls;
  for (int k = 0; k <= std::lround(duration_s * 100.0); ++k) {
    const testing::TruthSample truth = flight.At(k / 100.0);
    calls.emplace_back();
    sensors.Sample(k / 100.0, truth.x, truth.x_dot, &calls.back());
  }
  return calls;
}

InsEkfInitialState TruthStart(const InsEkfOptions& options) {
  const StateVector x0 = testing::ManoeuvreTruth().At(0.0).x;
  InsEkfInitialState init;
  init.position_ned_m = x0.segment<3>(ps::kNorth);
  init.velocity_ned_mps = x0.segment<3>(ps::kVNorth);
  init.euler_rad = x0.segment<3>(ps::kRoll);
  init.covariance =
      InitialCovariance(options, Eigen::Vector3d(2.0, 2.0, 4.0), Eigen::Vector3d::Constant(0.1), 0.05, 0.1);
  return init;
}

TEST(InsEkfLatencyTest, DelayedGnssEqualsFusingInTimeOrder) {
  // The same measurements twice: as delivered (GNSS 0.2 s late), and with each fix moved
  // to just after the other measurements of its time of validity.  Fusing at the time of
  // validity and re-running the steps since must give the in-order result.
  SensorOptions sensors = LoadSensorOptionsFile(TypicalSensorSetPath());
  sensors.gnss.latency_s = 0.2;
  const std::vector<std::vector<Measurement>> calls = Record(sensors, 20.0);
  const InsEkfOptions options = EstimatorOptionsFor(sensors, kGravity);
  InsEkf delayed(options), in_order(options);
  delayed.Initialize(TruthStart(options));
  in_order.Initialize(TruthStart(options));
  std::vector<std::vector<Measurement>> reordered(calls.size());
  for (size_t k = 0; k < calls.size(); ++k) {
    for (const Measurement& m : calls[k]) {
      if (std::holds_alternative<GnssMeasurement>(m)) {
        reordered[std::lround(TimeOfValidity(m) * 100.0)].push_back(m);
      } else {
        reordered[k].push_back(m);
      }
    }
  }
  std::vector<InnovationReport> reports_delayed, reports_in_order;
  for (size_t k = 0; k < calls.size(); ++k) {
    for (const Measurement& m : calls[k]) delayed.Process(m, &reports_delayed);
    for (const Measurement& m : reordered[k]) in_order.Process(m, &reports_in_order);
  }
  ASSERT_EQ(reports_delayed.size(), reports_in_order.size());
  const double state_difference = (delayed.state() - in_order.state()).cwiseAbs().maxCoeff();
  const double covariance_difference = (delayed.covariance() - in_order.covariance()).cwiseAbs().maxCoeff();
  std::printf("delayed vs in-order fusion after 20 s: max |state difference| %.3g, max |covariance difference| %.3g\n",
              state_difference, covariance_difference);
  EXPECT_LE(state_difference, 1e-12);
  EXPECT_LE(covariance_difference, 1e-15);
  // The GNSS innovations are the same (the baro and heading ones within the latency
  // are reported when they arrive, before the fix that is valid earlier).
  std::vector<double> nis_delayed, nis_in_order;
  for (const InnovationReport& r : reports_delayed) {
    if (r.kind == AidingKind::kGnssPosition || r.kind == AidingKind::kGnssVelocity) nis_delayed.push_back(r.nis);
  }
  for (const InnovationReport& r : reports_in_order) {
    if (r.kind == AidingKind::kGnssPosition || r.kind == AidingKind::kGnssVelocity) nis_in_order.push_back(r.nis);
  }
  EXPECT_EQ(nis_delayed, nis_in_order);
  EXPECT_EQ(nis_delayed.size(), 2u * 100u);  // fixes valid at 0, 0.2, ..., 19.8 s
}

TEST(InsEkfLatencyTest, MeasurementOlderThanTheHistoryIsRejected) {
  SensorOptions sensors = LoadSensorOptionsFile(TypicalSensorSetPath());
  sensors.gnss.latency_s = 0.2;
  InsEkfOptions options = EstimatorOptionsFor(sensors, kGravity);
  options.history_length = 10;  // 0.1 s at 100 Hz
  InsEkf filter(options);
  filter.Initialize(TruthStart(options));
  std::vector<InnovationReport> reports;
  for (const std::vector<Measurement>& call : Record(sensors, 2.0)) {
    for (const Measurement& m : call) filter.Process(m, &reports);
  }
  int too_old = 0, gnss = 0;
  for (const InnovationReport& r : reports) {
    if (r.kind == AidingKind::kGnssPosition || r.kind == AidingKind::kGnssVelocity) {
      ++gnss;
      too_old += r.status == UpdateStatus::kRejectedTooOld;
    }
  }
  EXPECT_GT(gnss, 0);
  EXPECT_EQ(too_old, gnss);
}

TEST(InsEkfInitialisationTest, InitialisesOnTheFirstFixAndTracks) {
  const SensorOptions sensors = LoadSensorOptionsFile(TypicalSensorSetPath());
  const InsEkfOptions options = EstimatorOptionsFor(sensors, kGravity);
  InsEkf filter(options);
  const testing::ManoeuvreTruth flight;
  SensorSuite suite(sensors, kGravity);
  std::vector<Measurement> measurements;
  std::vector<InnovationReport> reports;
  double initialised_at = -1.0;
  for (int k = 0; k <= 3000; ++k) {
    const double t = k / 100.0;
    const testing::TruthSample truth = flight.At(t);
    measurements.clear();
    suite.Sample(t, truth.x, truth.x_dot, &measurements);
    for (const Measurement& m : measurements) filter.Process(m, &reports);
    if (filter.initialized() && initialised_at < 0.0) initialised_at = t;
    if (k == 3000) {
      const InsEkfEstimate e = filter.Estimate();
      EXPECT_DOUBLE_EQ(e.time_s, t);
      EXPECT_LT((e.position_ned_m - truth.x.segment<3>(ps::kNorth)).norm(), 2.0);
      EXPECT_LT((e.velocity_ned_mps - truth.x.segment<3>(ps::kVNorth)).norm(), 0.1);
      EXPECT_LT(std::abs(WrapAngle(e.euler_rad(2) - truth.x(ps::kYaw))), 0.03);
      EXPECT_LT((e.euler_rad.head<2>() - truth.x.segment<2>(ps::kRoll)).norm(), 0.01);
      // Body rates: the last gyro sample minus the estimated bias.
      const ImuMeasurement& imu = std::get<ImuMeasurement>(measurements[0]);
      EXPECT_EQ(e.body_rate_rad_s, imu.gyro_rad_s - e.gyro_bias_rad_s);
      EXPECT_LT((e.body_rate_rad_s - truth.x.segment<3>(ps::kRollRate)).norm(), 0.02);
      // The Euler covariance is the attitude covariance mapped through the Euler Jacobian.
      Eigen::Vector3d euler;
      Eigen::Matrix3d J;
      ekf::EulerAngles<double>(e.quaternion, &euler, &J);
      EXPECT_LT((e.euler_covariance - J * e.covariance.block<3, 3>(6, 6) * J.transpose()).norm(), 1e-18);
      const StateVector plant_state = EstimatedPlantState(e, truth.x);
      EXPECT_EQ(plant_state.segment<3>(ps::kRoll), e.euler_rad);
      EXPECT_EQ(plant_state.tail<5>(), truth.x.tail<5>());
    }
  }
  // The first fix, valid at 0 s, arrives after the 0.11 s latency.
  EXPECT_NEAR(initialised_at, 0.11, 1e-12);
  EXPECT_EQ(reports.front().status, UpdateStatus::kNotInitialized);
}

TEST(InsEkfGatingTest, OutlierIsRejectedAndReported) {
  SensorOptions sensors = LoadSensorOptionsFile(TypicalSensorSetPath());
  const InsEkfOptions options = EstimatorOptionsFor(sensors, kGravity);
  InsEkf filter(options);
  filter.Initialize(TruthStart(options));
  const std::vector<std::vector<Measurement>> calls = Record(sensors, 5.0);
  for (const std::vector<Measurement>& call : calls) {
    for (const Measurement& m : call) filter.Process(m);
  }
  const testing::TruthSample truth = testing::ManoeuvreTruth().At(5.0);
  GnssMeasurement fix;
  fix.time_s = 5.0;
  fix.position_ned_m = truth.x.segment<3>(ps::kNorth) + Eigen::Vector3d(50.0, 0.0, 0.0);
  fix.velocity_ned_mps = truth.x.segment<3>(ps::kVNorth);
  BaroMeasurement baro;
  baro.time_s = 5.0;
  baro.altitude_m = std::numeric_limits<double>::quiet_NaN();
  const EkfStateVector before = filter.state();
  std::vector<InnovationReport> reports;
  filter.Process(baro, &reports);
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].status, UpdateStatus::kRejectedInvalid);
  EXPECT_EQ(filter.state(), before);
  filter.Process(fix, &reports);
  ASSERT_EQ(reports.size(), 3u);
  EXPECT_EQ(reports[1].kind, AidingKind::kGnssPosition);
  EXPECT_EQ(reports[1].status, UpdateStatus::kRejectedByGate);
  EXPECT_GT(reports[1].nis, options.gate_gnss_position);
  EXPECT_NEAR(reports[1].innovation(0), 50.0, 5.0);
  EXPECT_EQ(reports[2].status, UpdateStatus::kAccepted);
  // Only the velocity was fused: the position moved by what the velocity update implies.
  EXPECT_LT((filter.state().head<3>() - before.head<3>()).norm(), 0.5);
}

TEST(InsEkfBadInputTest, NumericalTroubleAndBadInputAreErrors) {
  const InsEkfOptions options;
  InsEkf filter(options);
  filter.Initialize(TruthStart(options));
  ImuMeasurement imu;
  imu.time_s = 0.0;
  imu.accel_mps2 = Eigen::Vector3d(0, 0, -kGravity);
  filter.Process(imu);
  BaroMeasurement ahead;
  ahead.time_s = 1.0;
  EXPECT_THROW(filter.Process(ahead), InputError);
  imu.time_s = 0.5;
  EXPECT_THROW(filter.Process(imu), InputError);  // gap longer than max_imu_interval_s
  imu.time_s = 0.01;
  imu.gyro_rad_s(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(filter.Process(imu), NumericalError);

  InsEkfInitialState bad = TruthStart(options);
  bad.covariance(3, 3) = -1.0;
  EXPECT_THROW(InsEkf(options).Initialize(bad), InputError);

  auto field_error = [](InsEkfOptions o) {
    try {
      InsEkf filter(o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  InsEkfOptions o;
  o.baro_std_m = 0.0;
  EXPECT_NE(field_error(o).find("baro_std_m: must be > 0"), std::string::npos) << field_error(o);
  o = InsEkfOptions();
  o.gyro_noise_density_rad_s_sqrt_hz = -1e-4;
  EXPECT_NE(field_error(o).find("gyro_noise_density_rad_s_sqrt_hz: must be >= 0"), std::string::npos);
  o = InsEkfOptions();
  o.history_length = 1;
  EXPECT_NE(field_error(o).find("history_length"), std::string::npos);
}

// Initialize accepts a covariance exactly when it is positive definite: dense symmetric
// matrices whose smallest eigenvalue (Eigen's eigensolver, the reference) is just above or
// just below zero, and one indefinite 2 x 2 block at each pair of neighbouring states.
TEST(InsEkfBadInputTest, PositiveDefinitenessAgreesWithTheEigenvalues) {
  const InsEkfOptions options;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, kEkfErrorStates, kEkfErrorStates> A;
    for (int i = 0; i < A.size(); ++i) A(i) = uniform(rng);
    const Eigen::Matrix<double, kEkfErrorStates, kEkfErrorStates> S = A * A.transpose();
    const double smallest = Eigen::SelfAdjointEigenSolver<decltype(A)>(S).eigenvalues()(0);
    const double target = trial % 2 == 0 ? 0.05 : -0.05;
    InsEkfInitialState initial = TruthStart(options);
    initial.covariance = S;
    initial.covariance.diagonal().array() += target - smallest;
    ASSERT_NEAR(Eigen::SelfAdjointEigenSolver<decltype(A)>(initial.covariance).eigenvalues()(0), target, 1e-9);
    if (target > 0.0) {
      EXPECT_NO_THROW(InsEkf(options).Initialize(initial)) << trial;
    } else {
      EXPECT_THROW(InsEkf(options).Initialize(initial), InputError) << trial;
    }
  }
  for (int j = 1; j < kEkfErrorStates; ++j) {
    InsEkfInitialState initial = TruthStart(options);
    initial.covariance.setIdentity();
    initial.covariance(j, j - 1) = initial.covariance(j - 1, j) = 0.9;
    EXPECT_NO_THROW(InsEkf(options).Initialize(initial)) << j;
    initial.covariance(j, j - 1) = initial.covariance(j - 1, j) = 1.1;  // eigenvalue -0.1
    EXPECT_THROW(InsEkf(options).Initialize(initial), InputError) << j;
  }
}

TEST(InsEkfBadInputTest, InfiniteImuSampleIsANumericalError) {
  const InsEkfOptions options;
  InsEkf filter(options);
  filter.Initialize(TruthStart(options));
  ImuMeasurement imu;
  imu.accel_mps2 = Eigen::Vector3d(0, 0, -kGravity);
  filter.Process(imu);
  imu.time_s = 0.01;
  imu.accel_mps2(1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(filter.Process(imu), NumericalError);
}

}  // namespace
}  // namespace heli
