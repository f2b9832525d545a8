// The backstepping controller's choices, as the flight library takes them (plain enums;
// their names for files and the command line are on the ground side,
// runtime/control/controller_types.h).
#pragma once

namespace heli {
namespace flight {

// Where the backstepping controller takes its virtual-control time derivatives from
// (docs/backstepping.md): the command filters; the generated chain-rule derivatives along
// the paper's simplified design model; or the generated Jacobians of the virtual controls
// times the full generated plant model f(x_hat, u, p_design) (what the design model leaves
// out, drag and rotor tilt among it, included).
enum class DerivativeSource { kFilter, kAnalytic, kModel };

// How the backstepping controller estimates the mass: the paper's Lyapunov law (the heave
// and position errors drive m_hat), or the force-balance least squares with a separate heave
// disturbance, the mass adapted only under vertical excitation (flight/control/mass_estimator.h).
enum class MassEstimator { kLyapunov, kForceBalance };

// The networks: the paper's least-parameter laws (one adaptive norm per network) or the
// classical full-weight networks (every weight adapted).
enum class NetworkKind { kLeastParameter, kFullWeights };

// The Scalar a flight-library build runs in.
enum class Precision { kDouble, kFloat };

}  // namespace flight
}  // namespace heli
