#include "identification/uncertainty.h"
#include "runtime/text.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <ceres/covariance.h>
#include <ceres/crs_matrix.h>
#include <ceres/manifold.h>

namespace heli {
namespace ident {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Regularised lower incomplete gamma P(a, x) by its series (x < a + 1).
double GammaSeries(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < 1000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-15) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Regularised upper incomplete gamma Q(a, x) by its continued fraction (x >= a + 1),
// evaluated with the modified Lentz method.
double GammaContinuedFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-15) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

// Column layout of the problem: every free block, reported ones first.
struct Columns {
  std::vector<double*> blocks;
  std::vector<int> offset;
  std::vector<int> size;
  int reported = 0;  // number of leading columns that are reported estimates
  int total = 0;
};

Columns LayOut(const CovarianceProblem& cp) {
  Columns c;
  auto add = [&](double* block) {
    c.blocks.push_back(block);
    c.offset.push_back(c.total);
    const int size = cp.problem->ParameterBlockSize(block);
    c.size.push_back(size);
    c.total += size;
  };
  for (double* b : cp.reported_blocks) add(b);
  c.reported = c.total;
  for (const auto& segment : cp.segment_blocks) {
    for (double* b : segment) add(b);
  }
  return c;
}

// A dense row of the Jacobian restricted to a set of columns.
struct DenseRows {
  std::vector<int> columns;  // global column indices
  MatrixXd rows;
};

DenseRows ExtractRows(const ceres::CRSMatrix& jacobian, int first_row, int num_rows) {
  DenseRows out;
  std::map<int, int> local;
  for (int r = first_row; r < first_row + num_rows; ++r) {
    for (int k = jacobian.rows[r]; k < jacobian.rows[r + 1]; ++k) local.emplace(jacobian.cols[k], 0);
  }
  int index = 0;
  for (auto& [column, position] : local) {
    position = index++;
    out.columns.push_back(column);
  }
  out.rows.setZero(num_rows, index);
  for (int r = 0; r < num_rows; ++r) {
    for (int k = jacobian.rows[first_row + r]; k < jacobian.rows[first_row + r + 1]; ++k) {
      out.rows(r, local[jacobian.cols[k]]) = jacobian.values[k];
    }
  }
  return out;
}

void Scatter(const DenseRows& rows, const MatrixXd& block, MatrixXd* full) {
  for (size_t i = 0; i < rows.columns.size(); ++i) {
    for (size_t j = 0; j < rows.columns.size(); ++j) {
      (*full)(rows.columns[i], rows.columns[j]) += block(i, j);
    }
  }
}

// Inverse of a symmetric positive semidefinite matrix; a pseudo-inverse when singular.
MatrixXd SymmetricInverse(const MatrixXd& m) {
  if (m.rows() == 0) return m;
  Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(m);
  const VectorXd& lambda = eigen.eigenvalues();
  const double threshold = std::max(lambda.cwiseAbs().maxCoeff(), 1e-300) * 1e-13;
  VectorXd inverse(lambda.size());
  for (int i = 0; i < lambda.size(); ++i) inverse(i) = lambda(i) > threshold ? 1.0 / lambda(i) : 0.0;
  return eigen.eigenvectors() * inverse.asDiagonal() * eigen.eigenvectors().transpose();
}

}  // namespace

std::string EstimateLabel(const Estimate& estimate) {
  if (estimate.kind == EstimateKind::kParameter) return estimate.name;
  return std::string(EstimateKindToString(estimate.kind)) + ":" + estimate.name;
}

double ChiSquareSurvival(double x, int k) {
  if (!(x > 0.0)) return 1.0;
  const double a = 0.5 * k, half_x = 0.5 * x;
  if (half_x < a + 1.0) return 1.0 - GammaSeries(a, half_x);
  return GammaContinuedFraction(a, half_x);
}

WhitenessTest LjungBoxTest(const std::vector<double>& autocorrelation, int samples, int lags,
                           double alpha) {
  WhitenessTest test;
  test.samples = samples;
  test.lags = std::min<int>(lags, static_cast<int>(autocorrelation.size()) - 1);
  test.lag1_autocorrelation = autocorrelation.size() > 1 ? autocorrelation[1] : 0.0;
  double q = 0.0;
  for (int l = 1; l <= test.lags; ++l) {
    q += autocorrelation[l] * autocorrelation[l] / std::max(1, samples - l);
  }
  test.ljung_box_q = samples * (samples + 2.0) * q;
  test.p_value = test.lags > 0 ? ChiSquareSurvival(test.ljung_box_q, test.lags) : 1.0;
  test.white = !(test.p_value < alpha);
  return test;
}

UncertaintyResult ComputeUncertainty(const CovarianceProblem& cp,
                                     const std::vector<std::string>& output_names,
                                     const UncertaintyOptions& options,
                                     std::vector<Estimate>* estimates) {
  UncertaintyResult result;
  ceres::Problem& problem = *cp.problem;
  const Columns columns = LayOut(cp);
  const int n_out = cp.num_outputs;
  const int n_reported = columns.reported;
  std::vector<Estimate>& est = *estimates;

  // --- Jacobian and residuals at the estimate (robustified as in the fit) -------------
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = columns.blocks;
  evaluate.residual_blocks = cp.sample_blocks;
  evaluate.residual_blocks.insert(evaluate.residual_blocks.end(), cp.other_blocks.begin(),
                                  cp.other_blocks.end());
  evaluate.apply_loss_function = true;
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  if (!problem.Evaluate(evaluate, &cost, &residuals, nullptr, &jacobian)) {
    result.warnings.push_back("uncertainty: the problem could not be evaluated at the estimate");
    return result;
  }
  const int n_rows = jacobian.num_rows;
  result.residual_variance_factor =
      n_rows > columns.total ? 2.0 * cost / (n_rows - columns.total) : kNaN;

  // --- residual autocorrelation per output, within segments ---------------------------
  std::vector<int> segment_first_row;
  int max_segment = 0, row = 0, total_samples = 0;
  for (const int samples : cp.segment_samples) {
    segment_first_row.push_back(row);
    row += samples * n_out;
    max_segment = std::max(max_segment, samples);
    total_samples += samples;
  }
  const int max_lag = std::max(1, max_segment - 1);
  std::vector<std::vector<double>> autocovariance(n_out, std::vector<double>(max_lag + 1, 0.0));
  for (size_t j = 0; j < cp.segment_samples.size(); ++j) {
    const int samples = cp.segment_samples[j];
    for (int o = 0; o < n_out; ++o) {
      auto r = [&](int k) { return residuals[segment_first_row[j] + k * n_out + o]; };
      for (int l = 0; l <= max_lag && l < samples; ++l) {
        double sum = 0.0;
        for (int k = 0; k + l < samples; ++k) sum += r(k) * r(k + l);
        autocovariance[o][l] += sum / total_samples;
      }
    }
  }
  std::vector<int> correction_lags(n_out, 0);
  bool coloured = false;
  for (int o = 0; o < n_out; ++o) {
    std::vector<double> rho(max_lag + 1, 0.0);
    const double gamma0 = autocovariance[o][0];
    for (int l = 0; l <= max_lag; ++l) rho[l] = gamma0 > 0.0 ? autocovariance[o][l] / gamma0 : 0.0;
    const int lags = std::min(options.whiteness_lags, std::max(1, max_segment / 4));
    WhitenessTest test = LjungBoxTest(rho, total_samples, lags, options.whiteness_alpha);
    result.whiteness.push_back(test);
    if (!test.white) {
      coloured = true;
      result.warnings.push_back(
          "residuals of " + output_names[o] + " are coloured (Ljung-Box Q = " + FormatNumber(test.ljung_box_q) +
          " over " + std::to_string(test.lags) + " lags, p = " + FormatNumber(test.p_value) +
          ", lag-1 autocorrelation " + FormatNumber(test.lag1_autocorrelation, 2) +
          "): the white-noise Cramer-Rao bound is optimistic" +
          (options.correct_coloured ? "; standard deviations are corrected for the autocorrelation"
                                    : ""));
    }
    // Lags for the correction: until the autocorrelation is lost in its own noise band,
    // three times over, within a segment.
    const double band = 2.0 / std::sqrt(static_cast<double>(total_samples));
    int crossing = 1;
    while (crossing < max_lag && std::abs(rho[crossing]) > band) ++crossing;
    correction_lags[o] = std::min(max_lag, std::max(5, 3 * crossing));
  }

  // --- parameters at a bound: flag, then hold fixed for the covariance ----------------
  std::vector<char> at_bound(n_reported, 0);
  for (int i = 0; i < n_reported; ++i) {
    const double tolerance = 1e-6 * std::max({std::abs(est[i].estimate), std::abs(est[i].initial), 1e-9});
    if (est[i].estimate - est[i].lower <= tolerance || est[i].upper - est[i].estimate <= tolerance) {
      at_bound[i] = 1;
      est[i].at_bound = true;
      result.warnings.push_back(
          est[i].name + " ended at its " +
          (est[i].estimate - est[i].lower <= tolerance ? "lower bound " + FormatNumber(est[i].lower, 6)
                                                       : "upper bound " + FormatNumber(est[i].upper, 6)) +
          " " + est[i].unit + ": the data pull it beyond; it is held fixed for the covariance and its "
          "standard deviation is not reported");
    }
  }
  // --- information matrix, and the reduced one of the reported unknowns ---------------
  MatrixXd information = MatrixXd::Zero(columns.total, columns.total);
  for (int r = 0; r < n_rows; ++r) {
    for (int a = jacobian.rows[r]; a < jacobian.rows[r + 1]; ++a) {
      for (int b = jacobian.rows[r]; b < jacobian.rows[r + 1]; ++b) {
        information(jacobian.cols[a], jacobian.cols[b]) += jacobian.values[a] * jacobian.values[b];
      }
    }
  }
  const int n_local = columns.total - n_reported;
  MatrixXd reduced = information.topLeftCorner(n_reported, n_reported);
  if (n_local > 0) {
    const MatrixXd h_rl = information.topRightCorner(n_reported, n_local);
    reduced -= h_rl * SymmetricInverse(information.bottomRightCorner(n_local, n_local)) * h_rl.transpose();
  }
  VectorXd scale(n_reported);
  for (int i = 0; i < n_reported; ++i) {
    scale(i) = est[i].scale;
    const double h = reduced(i, i);
    // Percentages of an estimate at zero say nothing (and overflow): not reported.
    est[i].insensitivity_percent =
        h > 0.0 && est[i].estimate != 0.0 ? 100.0 / (std::sqrt(h) * std::abs(est[i].estimate)) : kNaN;
  }
  // Identifiability of the reported unknowns that are free (not held at a bound).
  std::vector<int> free_reported;
  for (int i = 0; i < n_reported; ++i) {
    if (!at_bound[i]) free_reported.push_back(i);
  }
  const int n_free = static_cast<int>(free_reported.size());
  if (n_free > 0) {
    MatrixXd scaled(n_free, n_free);
    for (int i = 0; i < n_free; ++i) {
      for (int j = 0; j < n_free; ++j) {
        scaled(i, j) = scale(free_reported[i]) * reduced(free_reported[i], free_reported[j]) * scale(free_reported[j]);
      }
    }
    Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(scaled);
    const VectorXd& lambda = eigen.eigenvalues();
    for (int i = 0; i < lambda.size(); ++i) result.information_eigenvalues.push_back(lambda(i));
    result.condition_number = lambda(0) > 0.0 ? std::sqrt(lambda(lambda.size() - 1) / lambda(0))
                                              : std::numeric_limits<double>::infinity();
    for (int i = 0; i < lambda.size(); ++i) {
      const double relative_std = lambda(i) > 0.0 ? 1.0 / std::sqrt(lambda(i))
                                                  : std::numeric_limits<double>::infinity();
      if (!(relative_std > options.unidentifiable_relative_std)) continue;
      Combination combination;
      combination.relative_std = relative_std;
      std::vector<std::pair<double, int>> order;
      for (int k = 0; k < n_free; ++k) order.emplace_back(-std::abs(eigen.eigenvectors()(k, i)), k);
      std::sort(order.begin(), order.end());
      for (const auto& [magnitude, k] : order) {
        if (-magnitude < 0.1) break;
        const Estimate& e = est[free_reported[k]];
        combination.components.emplace_back(EstimateLabel(e), eigen.eigenvectors()(k, i));
      }
      std::string text;
      for (const auto& [name, coefficient] : combination.components) {
        text += (text.empty() ? "" : " ") + std::string(coefficient < 0 ? "- " : (text.empty() ? "" : "+ ")) +
                FormatNumber(std::abs(coefficient), 2) + " " + name;
      }
      result.warnings.push_back("unidentifiable combination (relative std " + FormatNumber(relative_std, 2) +
                                "): " + text + "; fix one of these, add a prior, or excite more");
      result.unidentifiable.push_back(combination);
    }
  }

  std::vector<const double*> covariance_blocks;
  std::vector<int> covariance_offset;
  for (size_t b = 0; b < columns.blocks.size(); ++b) {
    std::vector<int> fixed;
    for (int k = 0; k < columns.size[b]; ++k) {
      const int c = columns.offset[b] + k;
      if (c < n_reported && at_bound[c]) fixed.push_back(k);
    }
    if (static_cast<int>(fixed.size()) == columns.size[b]) {
      problem.SetParameterBlockConstant(columns.blocks[b]);
      continue;
    }
    if (!fixed.empty()) problem.SetManifold(columns.blocks[b], new ceres::SubsetManifold(columns.size[b], fixed));
    covariance_blocks.push_back(columns.blocks[b]);
    covariance_offset.push_back(columns.offset[b]);
  }

  // --- covariance with Ceres ------------------------------------------------------------
  ceres::Covariance::Options covariance_options;
  const double dense_bytes = 8.0 * n_rows * columns.total;
  covariance_options.algorithm_type =
      dense_bytes <= options.dense_covariance_limit_bytes ? ceres::DENSE_SVD : ceres::SPARSE_QR;
  result.method = covariance_options.algorithm_type == ceres::DENSE_SVD ? CovarianceMethod::kDenseSvd
                                                                        : CovarianceMethod::kSparseQr;
  covariance_options.apply_loss_function = true;
  covariance_options.num_threads = 1;
  // Ceres refuses (and logs) a rank-deficient information matrix unless asked for a
  // pseudo-inverse; when the free columns are rank deficient by its own criterion, ask
  // for the pseudo-inverse straight away.
  std::vector<int> free_columns;
  for (size_t b = 0; b < covariance_blocks.size(); ++b) {
    for (int k = 0; k < problem.ParameterBlockSize(covariance_blocks[b]); ++k) {
      const int c = covariance_offset[b] + k;
      if (!(c < n_reported && at_bound[c])) free_columns.push_back(c);
    }
  }
  MatrixXd free_information(free_columns.size(), free_columns.size());
  for (size_t i = 0; i < free_columns.size(); ++i) {
    for (size_t j = 0; j < free_columns.size(); ++j) free_information(i, j) = information(free_columns[i], free_columns[j]);
  }
  const VectorXd lambda = Eigen::SelfAdjointEigenSolver<MatrixXd>(free_information, Eigen::EigenvaluesOnly).eigenvalues();
  const bool rank_deficient = lambda.size() > 0 && !(lambda(0) > covariance_options.min_reciprocal_condition_number *
                                                                     lambda(lambda.size() - 1));
  bool computed = false;
  MatrixXd full = MatrixXd::Zero(columns.total, columns.total);
  for (int attempt = rank_deficient ? 1 : 0; attempt < 2 && !computed; ++attempt) {
    if (attempt == 1) {
      if (covariance_options.algorithm_type != ceres::DENSE_SVD) break;
      covariance_options.null_space_rank = -1;  // pseudo-inverse: drop the null space
    }
    ceres::Covariance covariance(covariance_options);
    if (covariance_blocks.empty() || !covariance.Compute(covariance_blocks, &problem)) continue;
    int size = 0;
    for (const double* b : covariance_blocks) size += problem.ParameterBlockSize(b);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> packed(size, size);
    if (!covariance.GetCovarianceMatrix(covariance_blocks, packed.data())) continue;
    std::vector<int> map;
    for (size_t b = 0; b < covariance_blocks.size(); ++b) {
      for (int k = 0; k < problem.ParameterBlockSize(covariance_blocks[b]); ++k) map.push_back(covariance_offset[b] + k);
    }
    for (int i = 0; i < size; ++i) {
      for (int j = 0; j < size; ++j) full(map[i], map[j]) = packed(i, j);
    }
    computed = full.allFinite();
    result.pseudo_inverse = attempt == 1;
  }
  if (!computed) {
    result.warnings.push_back(
        "covariance could not be computed (ceres::Covariance failed: the information matrix is "
        "singular or not finite); no standard deviations are reported");
    return result;
  }
  if (result.pseudo_inverse) {
    result.warnings.push_back(
        "the information matrix is rank deficient: the covariance is a pseudo-inverse and the "
        "standard deviations of the unidentifiable combinations above are meaningless");
  }
  result.available = true;

  // --- coloured-residual correction: C (sum_k,l J_k^T gamma(k - l) J_l) C ---------------
  MatrixXd middle = MatrixXd::Zero(columns.total, columns.total);
  for (size_t j = 0; j < cp.segment_samples.size(); ++j) {
    const int samples = cp.segment_samples[j];
    const DenseRows rows = ExtractRows(jacobian, segment_first_row[j], samples * n_out);
    MatrixXd local = MatrixXd::Zero(rows.columns.size(), rows.columns.size());
    for (int o = 0; o < n_out; ++o) {
      const double gamma0 = autocovariance[o][0];
      const int lags = std::min(correction_lags[o], samples - 1);
      for (int l = 0; l <= lags; ++l) {
        const double weight = (1.0 - static_cast<double>(l) / (lags + 1)) * autocovariance[o][l] /
                              std::max(gamma0, 1e-300);
        // Residuals are normalised, so gamma0 is about 1; dividing by it keeps the white
        // case exactly equal to the Cramer-Rao bound.
        if (weight == 0.0) continue;
        MatrixXd lagged = MatrixXd::Zero(local.rows(), local.cols());
        for (int k = 0; k + l < samples; ++k) {
          lagged.noalias() += rows.rows.row(k * n_out + o).transpose() * rows.rows.row((k + l) * n_out + o);
        }
        local += weight * (l == 0 ? lagged : MatrixXd(lagged + lagged.transpose()));
      }
    }
    Scatter(rows, local, &middle);
  }
  const int other_first = row;
  if (n_rows > other_first) {
    const DenseRows rows = ExtractRows(jacobian, other_first, n_rows - other_first);
    Scatter(rows, rows.rows.transpose() * rows.rows, &middle);
  }
  const MatrixXd corrected_full = full * middle * full;

  const MatrixXd crb = full.topLeftCorner(n_reported, n_reported);
  const MatrixXd corrected = corrected_full.topLeftCorner(n_reported, n_reported);
  result.corrected = coloured && options.correct_coloured;
  result.covariance = result.corrected ? corrected : crb;
  result.correlation = MatrixXd::Zero(n_reported, n_reported);
  for (int i = 0; i < n_reported; ++i) {
    est[i].std_crb = std::sqrt(std::max(crb(i, i), 0.0));
    est[i].std_corrected = std::sqrt(std::max(corrected(i, i), 0.0));
    if (at_bound[i]) continue;
    est[i].std = result.corrected ? est[i].std_corrected : est[i].std_crb;
    est[i].cr_percent = est[i].estimate != 0.0 ? 100.0 * est[i].std / std::abs(est[i].estimate) : kNaN;
  }
  for (int i = 0; i < n_reported; ++i) {
    for (int j = 0; j < n_reported; ++j) {
      const double d = std::sqrt(result.covariance(i, i) * result.covariance(j, j));
      result.correlation(i, j) = d > 0.0 ? result.covariance(i, j) / d : (i == j ? 1.0 : 0.0);
    }
  }
  for (int i = 0; i < n_reported; ++i) {
    if (at_bound[i]) continue;
    if (est[i].kind == EstimateKind::kParameter && est[i].cr_percent > options.cr_percent_limit) {
      result.warnings.push_back(est[i].name + ": Cramer-Rao bound " + FormatNumber(est[i].cr_percent) +
                                " % of the estimate (CIFER acceptance <= " +
                                FormatNumber(options.cr_percent_limit) + " %): poorly identified");
    }
    if (est[i].kind == EstimateKind::kParameter && est[i].insensitivity_percent > options.insensitivity_percent_limit) {
      result.warnings.push_back(est[i].name + ": insensitivity " + FormatNumber(est[i].insensitivity_percent) +
                                " % (CIFER acceptance <= " + FormatNumber(options.insensitivity_percent_limit) +
                                " %): the outputs hardly depend on it");
    }
    for (int j = i + 1; j < n_reported; ++j) {
      if (at_bound[j]) continue;
      if (std::abs(result.correlation(i, j)) > options.correlation_limit) {
        result.warnings.push_back("correlation " + FormatNumber(result.correlation(i, j), 3) + " between " +
                                  est[i].name + " and " + est[j].name + " (above " +
                                  FormatNumber(options.correlation_limit) + ")");
      }
    }
  }
  return result;
}

}  // namespace ident
}  // namespace heli
