# Default parameter set of the helicopter model.
#
# The self-consistent set of ../shared/reference/plant-model-reconstruction.md section 9,
# labelled as reconstructed: it is NOT the paper's Table 2, whose values did not survive.
# Tags in `source` follow the reference's legend:
#   [Z]  stated in the text of Zhou et al. 2017       [V-XCell] published X-Cell 60 value
#   [S]  suggested plausible value, not from a paper   [R] reconstructed model structure
# SI units; `unit` must match the model's unit string (see `heli model-info`).
name: zhou2017_reconstructed
description: >-
  Reconstructed default set for the Zhou et al. (2017) helicopter model (reference
  plant-model-reconstruction.md section 9); reproduces the reference's section 6.2 checks.
parameters:
  mass:                    {value: 7.495, unit: kg, source: "[Z] Zhou et al. 2017 Sect. 5.1: 7.495 kg including the 1.495 kg payload dropped at 25 s"}
  inertia_xx:              {value: 0.16, unit: kg*m^2, source: "[S] reference sec. 9: X-Cell 60 value 0.18 scaled by mass 7.5/8.2"}
  inertia_yy:              {value: 0.31, unit: kg*m^2, source: "[S] reference sec. 9: X-Cell 60 value 0.34 scaled by mass"}
  inertia_zz:              {value: 0.26, unit: kg*m^2, source: "[S] reference sec. 9: X-Cell 60 value 0.28 scaled by mass"}
  gravity:                 {value: 9.81, unit: m/s^2, source: "[S] reference sec. 5"}
  air_density:             {value: 1.225, unit: kg/m^3, source: "[S] ISA sea level, reference sec. 9"}
  rotor_radius:            {value: 0.80, unit: m, source: "[S] reference sec. 9: Raptor-90 class 0.78-0.81 m"}
  rotor_speed:             {value: 167.0, unit: rad/s, source: "[S] reference sec. 9 (X-Cell 60 value [V-XCell])"}
  blade_count:             {value: 2.0, unit: "1", source: "[S] reference sec. 9: two-bladed Raptor-type head"}
  blade_chord:             {value: 0.06, unit: m, source: "[S] reference sec. 9"}
  lift_curve_slope:        {value: 5.5, unit: 1/rad, source: "[S] reference sec. 9"}
  servo_gain:              {value: 1.0, unit: rad, source: "[S] K_a normalised to 1 rad per unit input so that the linkage gains below carry the reference's products K_col*K_a, K_lon*K_a, K_lat*K_a"}
  collective_linkage_gain: {value: 0.2, unit: "1", source: "[S] reference sec. 9: K_col*K_a = 0.2 rad"}
  lon_linkage_gain:        {value: 0.12, unit: "1", source: "[S] reference sec. 9: K_lon*K_a = 0.12 rad"}
  lat_linkage_gain:        {value: 0.12, unit: "1", source: "[S] reference sec. 9: K_lat*K_a = 0.12 rad"}
  collective_offset:       {value: 0.0, unit: rad, source: "[S] reference sec. 4.3 flag: offset not stated by Zhou; none, so hover needs delta_col > 0"}
  lon_cyclic_offset:       {value: 0.0, unit: rad, source: "[S] reference sec. 9: theta_lon0 = 0"}
  lat_cyclic_offset:       {value: 0.0, unit: rad, source: "[S] reference sec. 9: theta_lat0 = 0"}
  bell_mixing_gain:        {value: 0.5, unit: "1", source: "[S] reference sec. 9: K_bel = 0.5"}
  hiller_mixing_gain:      {value: 0.8, unit: "1", source: "[S] reference sec. 9: K_sb = 0.8"}
  rotor_time_constant:     {value: 0.05, unit: s, source: "[S] reference sec. 9: tau_m = 0.05 s"}
  flybar_time_constant:    {value: 0.25, unit: s, source: "[S] reference sec. 9: tau_s = 0.25 s"}
  flap_coupling_lon_lat:   {value: 0.0, unit: 1/s, source: "[S] reference sec. 9: A_bs = 0 (exists in Cai JAHS 2012, Zhou's use unknown)"}
  flap_coupling_lat_lon:   {value: 0.0, unit: 1/s, source: "[S] reference sec. 9: B_as = 0"}
  hub_stiffness:           {value: 54.0, unit: N*m/rad, source: "[S] reference sec. 9: k_beta = 54 (X-Cell value quoted from memory, not verified)"}
  hub_height:              {value: 0.235, unit: m, source: "[S] reference sec. 9 (X-Cell 60 h_mr [V-XCell])"}
  fuselage_area_x:         {value: 0.10, unit: m^2, source: "[S] reference sec. 9 (X-Cell 60 S_x [V-XCell])"}
  fuselage_area_y:         {value: 0.22, unit: m^2, source: "[S] reference sec. 9 (X-Cell 60 S_y [V-XCell])"}
  fuselage_area_z:         {value: 0.15, unit: m^2, source: "[S] reference sec. 9 (X-Cell 60 S_z [V-XCell])"}
  fin_area:                {value: 0.012, unit: m^2, source: "[S] reference sec. 9"}
  fin_lift_slope:          {value: 2.0, unit: 1/rad, source: "[S] reference sec. 9"}
  fin_arm:                 {value: 0.95, unit: m, source: "[S] reference sec. 9"}
  fin_height:              {value: 0.08, unit: m, source: "[S] reference sec. 9"}
  tail_induced_velocity:   {value: 0.0, unit: m/s, source: "[S] reference sec. 4.6 option: v_it = 0 (no tail rotor modelled; AVCS yaw channel)"}
  yaw_damping:             {value: -1.0, unit: 1/s, source: "[S] reference sec. 9: N_r = -1"}
  yaw_gyro_proportional:   {value: 4.0, unit: 1/s, source: "[S] reference sec. 9: N_1 = 4"}
  yaw_gyro_integral_gain:  {value: 9.0, unit: 1/s^2, source: "[S] reference sec. 9: N_2 = 9"}
  yaw_rate_command_gain:   {value: 3.0, unit: rad/s, source: "[S] reference sec. 9: K_r = 3 rad/s"}
