// The backstepping controller's internal-state layout (flight/control/backstepping_state_layout.h)
// against the layout written out by hand: the blocks back to back in their order, each of
// its size or absent, the entries where the laws, the filters, the observer and the
// force-balance estimator expect them; and computed at compile time.
#include "flight/control/backstepping_state_layout.h"

#include <gtest/gtest.h>

namespace heli {
namespace flight {
namespace {

using Layout = BacksteppingStateLayout;

constexpr Layout kPaper(NetworkKind::kLeastParameter, DerivativeSource::kFilter, MassEstimator::kLyapunov);
static_assert(kPaper.size() == 16 && kPaper.command_filters().offset == 6, "computed at compile time");

TEST(BacksteppingStateLayoutTest, BlocksFollowEachOtherInTheirOrder) {
  for (const NetworkKind networks : {NetworkKind::kLeastParameter, NetworkKind::kFullWeights}) {
    for (const DerivativeSource derivatives :
         {DerivativeSource::kFilter, DerivativeSource::kAnalytic, DerivativeSource::kModel}) {
      for (const MassEstimator mass : {MassEstimator::kLyapunov, MassEstimator::kForceBalance}) {
        const Layout layout(networks, derivatives, mass);
        const bool least = networks == NetworkKind::kLeastParameter;
        const bool model = derivatives == DerivativeSource::kModel;
        const bool force_balance = mass == MassEstimator::kForceBalance;
        const int adaptive = least ? 6 : 42, filters = 10, observer = model ? 6 : 0, estimator = force_balance ? 11 : 0;
        EXPECT_EQ(layout.adaptive().offset, 0);
        EXPECT_EQ(layout.adaptive().size, adaptive);
        EXPECT_EQ(layout.command_filters().offset, adaptive);
        EXPECT_EQ(layout.command_filters().size, filters);
        EXPECT_EQ(layout.disturbance_observer().offset, adaptive + filters);
        EXPECT_EQ(layout.disturbance_observer().present(), model);
        EXPECT_EQ(layout.mass_estimator().offset, adaptive + filters + observer);
        EXPECT_EQ(layout.mass_estimator().present(), force_balance);
        EXPECT_EQ(layout.size(), adaptive + filters + observer + estimator);
        EXPECT_EQ(layout.mass_estimate(), 0);
        EXPECT_EQ(layout.heave_bias(), least ? 5 : 1);
        for (int i = 0; i < 5; ++i) {
          EXPECT_EQ(layout.filter_value(i), adaptive + 2 * i);
          EXPECT_EQ(layout.filter_derivative(i), adaptive + 2 * i + 1);
        }
        if (model) {
          EXPECT_EQ(layout.observed_velocity(), adaptive + filters);
          EXPECT_EQ(layout.observed_disturbance(), adaptive + filters + 3);
        }
        if (force_balance) {
          EXPECT_EQ(layout.vertical_wind_estimate(), layout.mass_estimator().offset + kForceBalanceWindEstimate);
        }
      }
    }
  }
}

TEST(BacksteppingStateLayoutTest, NetworkEntriesAreTheGeneratedOnes) {
  const Layout least(NetworkKind::kLeastParameter, DerivativeSource::kFilter, MassEstimator::kLyapunov);
  for (int i = 0; i < bs::kNumNetworks; ++i) EXPECT_EQ(least.gamma_hat(i), bs::adaptive::kGammaHat1 + i);
  const Layout full(NetworkKind::kFullWeights, DerivativeSource::kFilter, MassEstimator::kLyapunov);
  int next = 2;  // after m_hat and d_hat_z
  for (int i = 0; i < bs::kNumNetworks; ++i) {
    EXPECT_EQ(full.weights(i).offset, next);
    EXPECT_EQ(full.weights(i).size, bs::kNumNodes[i] * bs::kNetworkOutputs[i]);
    next += full.weights(i).size;
  }
  EXPECT_EQ(next, full.adaptive().size);
}

}  // namespace
}  // namespace flight
}  // namespace heli
