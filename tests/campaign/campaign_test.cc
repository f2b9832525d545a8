// The campaign library against independent references: SplitMix64's published sequence,
// tabulated normal quantiles, binomial tail sums for the incomplete beta function, the
// closed forms of the Clopper-Pearson interval, numpy's percentiles, Spearman's formula
// without ties; the sampler's determinism (a sample's values from its index alone), Latin
// hypercube stratification, the laws' supports and moments; strict campaign files.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "runtime/campaign/campaign_sampling.h"
#include "runtime/campaign/campaign_spec.h"
#include "runtime/campaign/campaign_statistics.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/yaml_input.h"
#include "runtime/io/yaml_overrides.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

TEST(CampaignSamplingTest, SplitMix64MatchesThePublishedSequence) {
  // The generator's outputs from state 0 (Steele, Lea, Flood 2014; Vigna's splitmix64.c):
  // output k is the mixer of k * golden gamma.
  const std::uint64_t gamma = 0x9e3779b97f4a7c15ULL;
  EXPECT_EQ(SplitMix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(SplitMix64(gamma), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(SplitMix64(2 * gamma), 0x06c45d188009454fULL);
}

TEST(CampaignSamplingTest, UnitIntervalIsOpenAndUniformOnItsGrid) {
  EXPECT_GT(UnitInterval(0), 0.0);
  EXPECT_LT(UnitInterval(~0ULL), 1.0);
  EXPECT_EQ(UnitInterval(1ULL << 63), 0.5 + 0x1p-53);
  EXPECT_EQ(UnitInterval(~0ULL), 1.0 - 0x1p-53);
  EXPECT_EQ(UnitInterval(0), 0x1p-53);
}

TEST(CampaignSamplingTest, NormalQuantileMatchesTables) {
  // Abramowitz & Stegun table 26.5 and the usual critical values.
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(NormalQuantile(0.001), -3.090232306167814, 1e-13);
  EXPECT_NEAR(NormalQuantile(0.8413447460685429), 1.0, 1e-13);
  EXPECT_NEAR(NormalQuantile(1e-10), -6.361340902404056, 1e-11);
  for (double p = 1e-12; p < 1.0; p = p < 0.01 ? p * 3.7 : p + 0.0137) {
    EXPECT_NEAR(NormalCdf(NormalQuantile(p)), p, 1e-14 * std::max(p, 1e-2)) << p;
  }
}

// I_p(k, n - k + 1) is the binomial probability of at least k successes in n trials.
double BinomialTail(int k, int n, double p) {
  double sum = 0.0;
  for (int j = k; j <= n; ++j) {
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) + j * std::log(p) +
                    (n - j) * std::log1p(-p));
  }
  return sum;
}

TEST(CampaignStatisticsTest, IncompleteBetaMatchesBinomialTailsAndClosedForms) {
  for (const int n : {1, 5, 20, 200}) {
    for (int k = 1; k <= n; k += std::max(1, n / 7)) {
      for (const double p : {0.01, 0.2, 0.5, 0.77, 0.99}) {
        EXPECT_NEAR(RegularizedIncompleteBeta(k, n - k + 1, p), BinomialTail(k, n, p), 1e-12) << k << "/" << n;
      }
    }
  }
  EXPECT_NEAR(RegularizedIncompleteBeta(3.5, 1.0, 0.4), std::pow(0.4, 3.5), 1e-15);
  EXPECT_NEAR(RegularizedIncompleteBeta(1.0, 2.5, 0.3), 1.0 - std::pow(0.7, 2.5), 1e-15);
  EXPECT_NEAR(RegularizedIncompleteBeta(7.3, 7.3, 0.5), 0.5, 1e-14);
  EXPECT_EQ(RegularizedIncompleteBeta(2, 3, 0.0), 0.0);
  EXPECT_EQ(RegularizedIncompleteBeta(2, 3, 1.0), 1.0);
}

TEST(CampaignStatisticsTest, BetaQuantileInvertsTheIncompleteBeta) {
  for (const double a : {0.5, 1.0, 3.0, 40.0}) {
    for (const double b : {0.7, 2.0, 150.0}) {
      for (const double p : {0.025, 0.5, 0.975}) {
        EXPECT_NEAR(RegularizedIncompleteBeta(a, b, BetaQuantile(p, a, b)), p, 1e-12);
      }
    }
  }
  EXPECT_NEAR(BetaQuantile(0.3, 2.0, 1.0), std::sqrt(0.3), 1e-15);  // I_x(2, 1) = x^2
}

TEST(CampaignStatisticsTest, ClopperPearsonMatchesItsClosedFormsAndTables) {
  const double a = 0.025;  // half of 1 - 0.95
  for (const int n : {1, 10, 137}) {
    const ProportionInterval none = ClopperPearson(0, n);
    EXPECT_EQ(none.lower, 0.0);
    EXPECT_NEAR(none.upper, 1.0 - std::pow(a, 1.0 / n), 1e-13);
    const ProportionInterval all = ClopperPearson(n, n);
    EXPECT_NEAR(all.lower, std::pow(a, 1.0 / n), 1e-13);
    EXPECT_EQ(all.upper, 1.0);
    if (n > 1) {
      // One success: P(X >= 1) = 1 - (1 - p)^n = a at the lower end.
      EXPECT_NEAR(ClopperPearson(1, n).lower, 1.0 - std::pow(1.0 - a, 1.0 / n), 1e-13);
      // n - 1 successes: P(X <= n - 1) = 1 - p^n = a at the upper end.
      EXPECT_NEAR(ClopperPearson(n - 1, n).upper, std::pow(1.0 - a, 1.0 / n), 1e-13);
    }
  }
  // R: binom.test(5, 10)$conf.int = 0.1870860 0.8129140; binom.test(3, 50) = 0.01254859 0.16548195.
  const ProportionInterval half = ClopperPearson(5, 10);
  EXPECT_NEAR(half.lower, 0.1870860, 1e-7);
  EXPECT_NEAR(half.upper, 0.8129140, 1e-7);
  const ProportionInterval few = ClopperPearson(3, 50);
  EXPECT_NEAR(few.lower, 0.01254859, 1e-8);
  EXPECT_NEAR(few.upper, 0.16548195, 1e-8);
}

TEST(CampaignStatisticsTest, PercentilesAreNumpysLinearInterpolation) {
  std::vector<double> x(10);
  std::iota(x.begin(), x.end(), 1.0);  // numpy.percentile(range(1, 11), [5, 50, 95, 99])
  EXPECT_DOUBLE_EQ(Percentile(x, 0.05), 1.45);
  EXPECT_DOUBLE_EQ(Percentile(x, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(Percentile(x, 0.95), 9.55);
  EXPECT_DOUBLE_EQ(Percentile(x, 0.99), 9.91);
  EXPECT_DOUBLE_EQ(Percentile(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(x, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(Percentile({4.0}, 0.95), 4.0);
}

TEST(CampaignStatisticsTest, SpearmanMatchesTheFormulaAndHandlesTies) {
  // Without ties rho = 1 - 6 sum d^2 / (n (n^2 - 1)): d = (-1, 1, -1, 1, 0), rho = 0.8.
  EXPECT_NEAR(SpearmanCorrelation({1, 2, 3, 4, 5}, {2, 1, 4, 3, 5}), 0.8, 1e-14);
  // Any increasing transformation is a perfect rank correlation.
  EXPECT_NEAR(SpearmanCorrelation({0.1, 0.5, 2, 9}, {std::exp(0.1), std::exp(0.5), std::exp(2), std::exp(9)}), 1.0,
              1e-14);
  EXPECT_NEAR(SpearmanCorrelation({1, 2, 3, 4}, {8, 6, 4, 2}), -1.0, 1e-14);
  EXPECT_EQ(AverageRanks({10, 20, 20, 5}), (std::vector<double>{2, 3.5, 3.5, 1}));
  // Ties: the Pearson correlation of the average ranks (2, 3.5, 3.5, 1) and (1, 2, 3, 4):
  // deviations from 2.5 (-0.5, 1, 1, -1.5) and (-1.5, -0.5, 0.5, 1.5), so -1.5 / sqrt(4.5 * 5).
  EXPECT_NEAR(SpearmanCorrelation({10, 20, 20, 5}, {1, 2, 3, 4}), -1.5 / std::sqrt(4.5 * 5.0), 1e-14);
  EXPECT_TRUE(std::isnan(SpearmanCorrelation({1, 1, 1}, {1, 2, 3})));  // a constant input
}

TEST(CampaignSamplingTest, LatinHypercubeStrataArePermutationsFromSeedAndDimension) {
  const std::vector<std::uint32_t> a = LatinHypercubeStrata(7, 3, 1000);
  std::vector<std::uint32_t> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t i = 0; i < 1000; ++i) ASSERT_EQ(sorted[i], i);
  EXPECT_EQ(a, LatinHypercubeStrata(7, 3, 1000));
  EXPECT_NE(a, LatinHypercubeStrata(7, 4, 1000));
  EXPECT_NE(a, LatinHypercubeStrata(8, 3, 1000));
}

TEST(CampaignSamplingTest, DrawsStayInTheirSupportWithTheirMoments) {
  Distribution normal;
  normal.kind = Distribution::Kind::kNormal;
  normal.mean = 1.0, normal.standard_deviation = 0.1, normal.min = 0.9, normal.max = 1.3;
  Distribution lognormal;
  lognormal.kind = Distribution::Kind::kLognormal;
  lognormal.median = 0.02, lognormal.log_sigma = 0.5, lognormal.min = 0.0;
  Distribution tail;  // far in the upper tail: reflected to keep its precision
  tail.kind = Distribution::Kind::kNormal;
  tail.mean = 0.0, tail.standard_deviation = 1.0, tail.min = 9.0, tail.max = 10.0;
  const int n = 20000;
  double normal_sum = 0.0, tail_sum = 0.0;
  std::vector<double> logs;
  for (int i = 0; i < n; ++i) {
    const double u = UnitInterval(CounterHash(5, i, 0, 0));
    std::string text;
    const double x = DrawFromUniforms(normal, &u, &text)[0];
    ASSERT_GE(x, 0.9);
    ASSERT_LE(x, 1.3);
    normal_sum += x;
    logs.push_back(DrawFromUniforms(lognormal, &u, &text)[0]);
    const double t = DrawFromUniforms(tail, &u, &text)[0];
    ASSERT_GE(t, 9.0);
    ASSERT_LE(t, 10.0);
    tail_sum += t;
  }
  // The truncated normal's mean: mu + sigma (phi(a) - phi(b)) / (Phi(b) - Phi(a)), a = -1, b = 3.
  auto phi = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI); };
  const double mean = 1.0 + 0.1 * (phi(-1.0) - phi(3.0)) / (NormalCdf(3.0) - NormalCdf(-1.0));
  EXPECT_NEAR(normal_sum / n, mean, 4 * 0.1 / std::sqrt(n));
  const double upper = 0.5 * std::erfc(9.0 / std::sqrt(2.0)) - 0.5 * std::erfc(10.0 / std::sqrt(2.0));
  EXPECT_NEAR(tail_sum / n, (phi(9.0) - phi(10.0)) / upper, 4 * 0.11 / std::sqrt(n));  // about 9 + 1/9
  std::sort(logs.begin(), logs.end());
  EXPECT_NEAR(logs[n / 2], 0.02, 0.02 * 0.5 * 4 / std::sqrt(n) * 1.3);
}

TEST(CampaignSamplingTest, ImpossibleLawsAreRefused) {
  Distribution d;
  d.kind = Distribution::Kind::kUniform;
  d.min = 2.0, d.max = 1.0;
  EXPECT_THROW(CheckDistribution(d, "f.yaml:3:5", "dispersions[0]"), InputError);
  d.kind = Distribution::Kind::kNormal;
  d.min = 50.0, d.max = 51.0;  // 50 standard deviations away: no probability left
  EXPECT_THROW(CheckDistribution(d, "f.yaml:3:5", "dispersions[0]"), InputError);
  d.kind = Distribution::Kind::kLognormal;
  d.median = -1.0, d.min = 0.0, d.max = std::numeric_limits<double>::infinity();
  EXPECT_THROW(CheckDistribution(d, "f.yaml:3:5", "dispersions[0]"), InputError);
}

// A campaign file with `dispersions` over a shipped scenario.
std::string CampaignFile(const std::string& name, const std::string& dispersions,
                         const std::string& sampling = "random", int samples = 64) {
  return testing::WriteText(name, "name: t\nscenario: /nonexistent.yaml\nsamples: " + std::to_string(samples) +
                                      "\nseed: 3\nsampling: " + sampling + "\ndispersions:\n" + dispersions);
}

TEST(CampaignSpecTest, SampleValuesDependOnSeedAndIndexAlone) {
  const std::string path = CampaignFile("values.yaml",
                                        "  - {key: a, distribution: uniform, min: 2, max: 3}\n"
                                        "  - {key: b, distribution: grid, from: 0, to: 2, step: 1}\n"
                                        "  - {key: c, distribution: choice, values: [x, y], weights: [3, 1]}\n"
                                        "  - {key: d, distribution: seed}\n"
                                        "  - {key: e, distribution: direction, plane: horizontal}\n"
                                        "  - {key: f, distribution: grid, values: [filter, analytic]}\n");
  const CampaignSpec spec = LoadCampaignSpec(path);
  const CampaignSampler sampler(spec), again(spec);
  ASSERT_EQ(sampler.grid_points(), 6);
  ASSERT_EQ(sampler.total_samples(), 6 * 64);
  int x_count = 0;
  for (std::int64_t i = sampler.total_samples(); i-- > 0;) {  // backwards: order must not matter
    const std::vector<DispersedValue> v = sampler.Values(i), w = again.Values(i);
    for (size_t k = 0; k < v.size(); ++k) ASSERT_EQ(v[k].text, w[k].text);
    ASSERT_GE(v[0].components[0], 2.0);
    ASSERT_LE(v[0].components[0], 3.0);
    // Grids in mixed radix, the last the fastest; replicates share their random numbers.
    EXPECT_EQ(v[1].components[0], static_cast<double>((i / 64) / 2));
    EXPECT_EQ(v[5].text, (i / 64) % 2 ? "analytic" : "filter");
    EXPECT_EQ(v[0].text, sampler.Values(i % 64)[0].text);
    const double seed = v[3].components[0];
    EXPECT_TRUE(seed >= 0 && seed <= 2147483647.0 && seed == std::floor(seed));
    EXPECT_NEAR(std::hypot(v[4].components[0], v[4].components[1]), 1.0, 1e-15);
    EXPECT_EQ(v[4].components[2], 0.0);
    x_count += v[2].text == "x";
  }
  EXPECT_NEAR(x_count / (6.0 * 64), 0.75, 0.1);
}

// A law that can draw outside its key's declared range is refused before anything flies:
// an unbounded normal on the plant's mass (whose draws below 0.1 kg would fail runs
// mid-campaign), a uniform delay past the 10 s bound.  Laws inside the range pass.
TEST(CampaignSpecTest, LawsMustStayInsideTheirKeysDeclaredRange) {
  const YAML::Node scenario = YAML::Load("reference: {type: square}\n");
  auto error = [&](const std::string& law) -> std::string {
    try {
      CheckDispersionRanges(LoadCampaignSpec(CampaignFile("ranges.yaml", "  - " + law + "\n")), "s.yaml", scenario);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error("{key: plant_parameters.mass, distribution: normal, mean: 7.5, standard_deviation: 1}")
                .find("ranges.yaml:7:5: dispersions[0]: scenario s.yaml: plant_parameters.mass: an unbounded normal "
                      "can draw values outside the key's range"),
            std::string::npos)
      << error("{key: plant_parameters.mass, distribution: normal, mean: 7.5, standard_deviation: 1}");
  EXPECT_NE(error("{key: simulation.input_delay_s, distribution: uniform, min: 0, max: 20}")
                .find("simulation.input_delay_s: must be <= 10, got 20 (the law's upper end"),
            std::string::npos);
  EXPECT_NE(error("{key: reference.side_m, distribution: grid, values: [0, 10]}").find("must be > 0, got 0"),
            std::string::npos);
  EXPECT_EQ(error("{key: plant_parameters.mass, distribution: normal, mean: 7.5, standard_deviation: 1, min: 6, "
                  "max: 9}"),
            "");
  EXPECT_EQ(error("{key: wind.turbulence.seed, distribution: seed}"), "");
  EXPECT_EQ(error("{key: wind.gust.direction, distribution: direction}"), "");
  EXPECT_EQ(error("{key: no.such.key, distribution: uniform, min: 0, max: 1}"), "");  // the loader names it
}

TEST(CampaignSpecTest, LatinHypercubeFillsEveryStratumOfEveryLaw) {
  const std::string path = CampaignFile("lhs.yaml",
                                        "  - {key: a, distribution: uniform, min: 0, max: 1}\n"
                                        "  - {key: b, distribution: uniform, min: 10, max: 20}\n",
                                        "latin_hypercube");
  const CampaignSpec spec = LoadCampaignSpec(path);
  const CampaignSampler sampler(spec);
  std::set<int> a_strata, b_strata;
  for (std::int64_t i = 0; i < 64; ++i) {
    const std::vector<DispersedValue> v = sampler.Values(i);
    a_strata.insert(static_cast<int>(v[0].components[0] * 64));
    b_strata.insert(static_cast<int>((v[1].components[0] - 10.0) / 10.0 * 64));
  }
  EXPECT_EQ(a_strata.size(), 64u);
  EXPECT_EQ(b_strata.size(), 64u);
}

TEST(CampaignSpecTest, BadCampaignFilesNameTheLineAndKey) {
  struct Case {
    std::string dispersions, key, message;
  };
  for (const Case& c : std::vector<Case>{
           {"  - {key: a, distribution: uniform, min: 3, max: 2}\n", "dispersions[0]", "min < max"},
           {"  - {key: a, distribution: normal, mean: 1, standard_deviation: 0}\n", "dispersions[0]",
            "standard_deviation > 0"},
           {"  - {key: a, distribution: lognormal, median: 1, sigma: -1}\n", "dispersions[0]", "sigma > 0"},
           {"  - {key: a, distribution: poisson, mean: 1}\n", "dispersions[0].distribution", "not one of"},
           {"  - {key: a, distribution: uniform, min: 0, max: 1, mode: 2}\n", "dispersions[0].mode", "unknown key"},
           {"  - {key: a, distribution: choice, values: [1, 2], weights: [0, 0]}\n", "dispersions[0]", "sum to 0"},
           {"  - {key: a, distribution: grid, from: 0, to: 1e9, step: 1}\n", "dispersions[0]", "at most"},
           {"  - {key: a, distribution: seed}\n  - {key: a, distribution: seed}\n", "dispersions[1].key", "twice"},
       }) {
    const std::string path = CampaignFile("bad.yaml", c.dispersions);
    try {
      LoadCampaignSpec(path);
      ADD_FAILURE() << c.dispersions << " was accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path + ":"), std::string::npos) << what;
      EXPECT_NE(what.find(c.key), std::string::npos) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
    }
  }
  EXPECT_THROW(LoadCampaignSpec(CampaignFile("zero.yaml", "  []\n", "random", 0)), InputError);
}

TEST(YamlFileCacheTest, ParsesEachFileOnceAndKeepsItAsFirstRead) {
  const std::string path = testing::WriteText("cached.yaml", "a: 1\nb: [2, 3]\n");
  YamlFileCache cache;
  {
    const YamlFileCache::Scope scope(&cache);
    YamlDocument first = LoadYamlFile(path);
    EXPECT_EQ(first.root["a"].as<int>(), 1);
    EXPECT_EQ(first.root["b"].Mark().line, 1);  // the first load is the parse itself, with its lines
    first.root["a"] = 5;                        // a caller's changes stay its own
  }
  testing::WriteText("cached.yaml", "a: 2\n");
  {
    const YamlFileCache::Scope scope(&cache);
    EXPECT_EQ(LoadYamlFile(path).root["a"].as<int>(), 1);  // as first read
    const YamlFileCache::Scope direct(nullptr);
    EXPECT_EQ(LoadYamlFile(path).root["a"].as<int>(), 2);  // from the file
  }
  EXPECT_EQ(LoadYamlFile(path).root["a"].as<int>(), 2);  // no scope: from the file
  ASSERT_EQ(cache.Files().size(), 1u);
  EXPECT_EQ(cache.Files()[0].first, path);
  EXPECT_EQ(cache.Files()[0].second, Fnv1a64("a: 1\nb: [2, 3]\n"));
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);   // FNV-1a's offset basis
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);  // the reference implementation's hash of "a"
}

TEST(YamlFileCacheTest, ParsesEachOverrideOnceAndHandsOutCopies) {
  YamlFileCache cache;
  const YamlFileCache::Scope scope(&cache);
  int parses = 0;
  const auto parse = [&] {
    ++parses;
    return YAML::Load("{magnitude: 1, axes: ned}");
  };
  YAML::Node first = YamlFileCache::Parsed("gust", parse);
  first["magnitude"] = 7;  // a caller's changes stay its own
  EXPECT_EQ(YamlFileCache::Parsed("gust", parse)["magnitude"].as<int>(), 1);
  EXPECT_EQ(parses, 1);
  // A campaign's fixed override, then a sample's value inside it, on two runs' documents.
  for (int run = 0; run < 2; ++run) {
    YAML::Node root = YAML::Load("wind: {}");
    ApplyOverride(root, "wind.gust={shape: one_minus_cosine, magnitude: 0}");
    EXPECT_EQ(root["wind"]["gust"]["magnitude"].as<double>(), 0.0) << run;
    ApplyOverride(root, "wind.gust.magnitude=" + std::to_string(5 + run));
    EXPECT_EQ(root["wind"]["gust"]["magnitude"].as<double>(), 5.0 + run) << run;
  }
  EXPECT_THROW(YamlFileCache::Parsed("bad", []() -> YAML::Node { throw InputError("bad"); }), InputError);
  EXPECT_EQ(YamlFileCache::Parsed("bad", [] { return YAML::Node(2); }).as<int>(), 2);  // the throw kept nothing
  // The oldest keys go first once more are kept than kMaxParsedTrees.
  for (std::size_t k = 0; k < YamlFileCache::kMaxParsedTrees; ++k) {
    YamlFileCache::Parsed("key " + std::to_string(k), [&] { return YAML::Node(k); });
  }
  YamlFileCache::Parsed("gust", parse);
  EXPECT_EQ(parses, 2);
}

}  // namespace
}  // namespace heli
