# Backstepping gains layer: the force-balance mass estimator instead of the paper's
# Lyapunov mass law (docs/backstepping.md, "The mass apart from the wind"), layered on
# backstepping.yaml (and backstepping_robust.yaml):
#   file: [gains/backstepping.yaml, gains/backstepping_robust.yaml, gains/backstepping_force_balance.yaml]
# The take-off mass is known (it is weighed); the estimator refuses to learn a mass in hover,
# so it cannot start from the paper's 0.5 kg.
mass_estimator: force_balance
initial_mass_estimate_kg: 7.495   # [kg], zhou2017_reconstructed's take-off mass
