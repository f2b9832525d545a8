# Classical full-weight RBF networks (backstepping_full_weights), layered on
# gains/backstepping.yaml: same laws, centres and widths; every weight adapted,
# W_i_dot = weight_rate_i (H_i e_i^T - weight_leakage_i W_i).  Chosen by a short scan
# (docs/backstepping.md); not from the paper, which does not fly this variant.
weight_rate: [20, 20, 10, 10]          # Gamma_i [unit of W per (unit of e * s)]
weight_leakage: [0.01, 0.1, 0.001, 0.1]  # sigma_i, leakage (sigma modification), as xi_i
