# X-Cell 60 SE (Gavrilets) in the Zhou/Cai model structure.
#
# Values tagged [V-XCell] are published X-Cell 60 values, verified through the Julia port
# RoboticExplorationLab/RobotZoo.jl src/helicopter.jl that cites Gavrilets (reference
# plant-model-reconstruction.md sec. 5, 7; identification-anchors.md sec. 1.4).  [M] marks
# values recalled from Gavrilets 2001 by the reference and NOT verified.  Everything
# else is marked [S] and taken from the default set (zhou2017_reconstructed): the
# X-Cell has no published value in this model's parametrisation for it.
name: xcell60
description: >-
  X-Cell 60 SE, 8.2 kg: published Gavrilets values where they exist, the rest marked and
  taken from the reconstructed default set.
parameters:
  mass:                    {value: 8.2, unit: kg, source: "[V-XCell] Gavrilets X-Cell 60 SE, via RobotZoo.jl"}
  inertia_xx:              {value: 0.18, unit: kg*m^2, source: "[V-XCell] via RobotZoo.jl"}
  inertia_yy:              {value: 0.34, unit: kg*m^2, source: "[V-XCell] via RobotZoo.jl"}
  inertia_zz:              {value: 0.28, unit: kg*m^2, source: "[V-XCell] via RobotZoo.jl"}
  gravity:                 {value: 9.81, unit: m/s^2, source: "[S] as the default set"}
  air_density:             {value: 1.204, unit: kg/m^3, source: "[V-XCell] value used by RobotZoo.jl"}
  rotor_radius:            {value: 0.775, unit: m, source: "[V-XCell] via RobotZoo.jl"}
  rotor_speed:             {value: 167.0, unit: rad/s, source: "[V-XCell] via RobotZoo.jl"}
  blade_count:             {value: 2.0, unit: "1", source: "[M] Gavrilets 2001, recalled by the reference, not verified"}
  blade_chord:             {value: 0.058, unit: m, source: "[M] Gavrilets 2001, recalled by the reference, not verified"}
  lift_curve_slope:        {value: 5.5, unit: 1/rad, source: "[M] Gavrilets 2001 a_mr = 5.5, recalled, not verified"}
  servo_gain:              {value: 1.0, unit: rad, source: "[S] normalised as in the default set"}
  collective_linkage_gain: {value: 0.2, unit: "1", source: "[S] as the default set"}
  lon_linkage_gain:        {value: 0.12, unit: "1", source: "[S] as the default set (Gavrilets' A_lon = 4.2 rad/rad is a different parametrisation)"}
  lat_linkage_gain:        {value: 0.12, unit: "1", source: "[S] as the default set (Gavrilets' B_lat = 4.2 rad/rad is a different parametrisation)"}
  collective_offset:       {value: 0.0, unit: rad, source: "[S] as the default set"}
  lon_cyclic_offset:       {value: 0.0, unit: rad, source: "[S] as the default set"}
  lat_cyclic_offset:       {value: 0.0, unit: rad, source: "[S] as the default set"}
  bell_mixing_gain:        {value: 0.5, unit: "1", source: "[S] as the default set"}
  hiller_mixing_gain:      {value: 0.8, unit: "1", source: "[S] as the default set"}
  rotor_time_constant:     {value: 0.05, unit: s, source: "[S] as the default set"}
  flybar_time_constant:    {value: 0.12, unit: s, source: "[M] 16/(gamma_fb Omega) with flybar Lock number 0.8 (Gavrilets 2001, recalled, not verified)"}
  flap_coupling_lon_lat:   {value: 0.0, unit: 1/s, source: "[S] as the default set"}
  flap_coupling_lat_lon:   {value: 0.0, unit: 1/s, source: "[S] as the default set"}
  hub_stiffness:           {value: 54.0, unit: N*m/rad, source: "[M] Gavrilets 2001 K_beta = 54, recalled, not verified"}
  hub_height:              {value: 0.235, unit: m, source: "[V-XCell] h_mr via RobotZoo.jl"}
  fuselage_area_x:         {value: 0.10, unit: m^2, source: "[V-XCell] via RobotZoo.jl"}
  fuselage_area_y:         {value: 0.22, unit: m^2, source: "[V-XCell] via RobotZoo.jl"}
  fuselage_area_z:         {value: 0.15, unit: m^2, source: "[V-XCell] via RobotZoo.jl"}
  fin_area:                {value: 0.012, unit: m^2, source: "[S] as the default set"}
  fin_lift_slope:          {value: 2.0, unit: 1/rad, source: "[S] as the default set"}
  fin_arm:                 {value: 0.91, unit: m, source: "[S] X-Cell tail-rotor arm l_tr = 0.91 m [V-XCell] used for the fin"}
  fin_height:              {value: 0.08, unit: m, source: "[S] X-Cell tail-rotor height h_tr = 0.08 m [V-XCell] used for the fin"}
  tail_induced_velocity:   {value: 0.0, unit: m/s, source: "[S] as the default set"}
  yaw_damping:             {value: -1.0, unit: 1/s, source: "[S] as the default set"}
  yaw_gyro_proportional:   {value: 4.0, unit: 1/s, source: "[S] as the default set"}
  yaw_gyro_integral_gain:  {value: 9.0, unit: 1/s^2, source: "[S] as the default set"}
  yaw_rate_command_gain:   {value: 3.0, unit: rad/s, source: "[S] as the default set"}
