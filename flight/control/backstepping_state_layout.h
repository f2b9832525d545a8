// Where the backstepping controller keeps each of its internal states z, from one table:
// the blocks in the order they sit in z, each with its size under the settings (0: the
// block is absent).  Computed once from the settings, the way PX4's generated state
// structs give every estimator state its index and size: each offset the controller uses,
// its number of internal states and its log columns read this layout, so that a new block
// is one row of the table.  constexpr, without allocation or exceptions: it builds for the
// flight computer as it is.
//
//   block                 size                                         present
//   adaptive              bs::adaptive::kSize (least-parameter),       always
//                         bs::kNumFullWeightStates (full weights)
//   command_filters       2 per filtered virtual control (value,       always
//                         derivative): alpha_V (2), alpha_R (2), alpha_psi
//   disturbance_observer  6: v_hat (NED, 3), d_hat_a (3)               derivatives: model, or
//                                                                      disturbance_compensation
//   mass_estimator        kForceBalanceStates                          mass_estimator: force_balance
//
// The adaptive block comes first, so that the adaptation rates (the head of dz/dt) index as
// z does.  Within it the mass estimate comes first for both networks; the least-parameter
// networks hold Gamma_hat_1..4 and the heave bias at bs::adaptive's indices, the
// full-weight networks the heave bias and every weight at bs::kFullWeight*.
#pragma once

#include "flight/control/controller_types.h"
#include "flight/control/mass_estimator.h"
#include "generated/backstepping/model_info.h"

namespace heli {

namespace bs = gen::backstepping;

namespace flight {

static_assert(bs::adaptive::kMassEstimate == bs::kFullWeightMassEstimate, "m_hat first in both networks");
static_assert(bs::adaptive::kGammaHat4 == bs::adaptive::kGammaHat1 + bs::kNumNetworks - 1, "Gamma_hat_1..4 contiguous");
static_assert(bs::filtered::kSize == bs::virtual_control::kSize, "one command filter per virtual control");

// A contiguous run of internal states: z(offset) .. z(offset + size - 1).
struct StateBlock {
  int offset = 0;
  int size = 0;
  constexpr bool present() const { return size > 0; }
};

class BacksteppingStateLayout {
 public:
  // The blocks, in the order they sit in z.
  enum Block : int { kAdaptive, kCommandFilters, kDisturbanceObserver, kMassEstimator, kNumBlocks };
  static constexpr int kStatesPerFilter = 2;  // value, derivative
  static constexpr int kNumFilters = bs::virtual_control::kSize;
  static constexpr int kNumObserverStates = 6;

  constexpr BacksteppingStateLayout(NetworkKind networks, DerivativeSource derivatives, MassEstimator mass_estimator,
                                    bool disturbance_compensation = false)
      : networks_(networks) {
    const int sizes[kNumBlocks] = {
        networks == NetworkKind::kLeastParameter ? bs::adaptive::kSize : bs::kNumFullWeightStates,
        kStatesPerFilter * kNumFilters,
        derivatives == DerivativeSource::kModel || disturbance_compensation ? kNumObserverStates : 0,
        mass_estimator == MassEstimator::kForceBalance ? kForceBalanceStates : 0,
    };
    int offset = 0;
    for (int b = 0; b < kNumBlocks; ++b) {
      blocks_[b] = StateBlock{offset, sizes[b]};
      offset += sizes[b];
    }
    size_ = offset;
  }

  // Number of internal states.
  constexpr int size() const { return size_; }
  constexpr StateBlock block(Block b) const { return blocks_[b]; }
  constexpr StateBlock adaptive() const { return blocks_[kAdaptive]; }
  constexpr StateBlock command_filters() const { return blocks_[kCommandFilters]; }
  constexpr StateBlock disturbance_observer() const { return blocks_[kDisturbanceObserver]; }
  constexpr StateBlock mass_estimator() const { return blocks_[kMassEstimator]; }

  // --- entries, as indices of z ---------------------------------------------------------
  constexpr int mass_estimate() const { return adaptive().offset + bs::adaptive::kMassEstimate; }
  constexpr int heave_bias() const {
    return adaptive().offset + (least_parameter() ? int{bs::adaptive::kHeaveBias} : int{bs::kFullWeightHeaveBias});
  }
  // Least-parameter networks: Gamma_hat_(i+1), i = 0 .. bs::kNumNetworks - 1.
  constexpr int gamma_hat(int i) const { return adaptive().offset + bs::adaptive::kGammaHat1 + i; }
  // Full-weight networks: the weights of network i (nodes x outputs, node by node).
  constexpr StateBlock weights(int i) const {
    return StateBlock{adaptive().offset + bs::kFullWeightOffsets[i], bs::kNumNodes[i] * bs::kNetworkOutputs[i]};
  }
  // Command filter i (bs::virtual_control order): its value (the filtered virtual control)
  // and its derivative estimate (entry i of bs::filtered).
  constexpr int filter_value(int i) const { return command_filters().offset + kStatesPerFilter * i; }
  constexpr int filter_derivative(int i) const { return filter_value(i) + 1; }
  // Disturbance observer: v_hat (3), then d_hat_a (3).
  constexpr int observed_velocity() const { return disturbance_observer().offset; }
  constexpr int observed_disturbance() const { return disturbance_observer().offset + 3; }
  // Force-balance mass estimator: its states (ForceBalanceEstimator::State), w_hat among them.
  constexpr int vertical_wind_estimate() const { return mass_estimator().offset + kForceBalanceWindEstimate; }

 private:
  constexpr bool least_parameter() const { return networks_ == NetworkKind::kLeastParameter; }

  NetworkKind networks_;
  StateBlock blocks_[kNumBlocks] = {};
  int size_ = 0;
};

}  // namespace flight
}  // namespace heli
