# Assumed parameter set of the Align TREX 550 flybarless helicopter of the real hover
# flight ../shared/data/trex550_hover.csv, as the start point of identification.
#
# Nothing here is measured: the flight came without a parameter set.  Values marked [S]
# are plausible figures for a 550-class electric helicopter (about 1.23 m rotor diameter,
# flybarless head, Pixhawk); the others are kept from the default set.  Flybarless: the
# Hiller gain is 0 (no stabilizer bar) and the Bell gain 1 (the swash plate drives the
# blades directly).  The collective gain is chosen so that the model hovers at the logged
# mean collective input 0.42.  Identification replaces the rotor and flapping values.
name: trex550_assumed
description: >-
  Assumed (not measured) parameters of the TREX 550 flybarless helicopter of the shared hover
  flight; a start point for identification.
parameters:
  mass:                    {value: 3.6, unit: kg, source: "[S] 550-class electric helicopter with 6S battery and Pixhawk, about 3.6 kg"}
  inertia_xx:              {value: 0.05, unit: kg*m^2, source: "[S] 550-class helicopter, roll"}
  inertia_yy:              {value: 0.15, unit: kg*m^2, source: "[S] 550-class helicopter, pitch"}
  inertia_zz:              {value: 0.14, unit: kg*m^2, source: "[S] 550-class helicopter, yaw"}
  gravity:                 {value: 9.81, unit: m/s^2, source: "default set: [S] reference sec. 5"}
  air_density:             {value: 1.225, unit: kg/m^3, source: "default set: [S] ISA sea level, reference sec. 9"}
  rotor_radius:            {value: 0.615, unit: m, source: "[S] TREX 550: about 1.23 m main-rotor diameter"}
  rotor_speed:             {value: 230.0, unit: rad/s, source: "[S] typical hover head speed about 2200 rpm"}
  blade_count:             {value: 2.0, unit: "1", source: "default set: [S] reference sec. 9: two-bladed Raptor-type head"}
  blade_chord:             {value: 0.05, unit: m, source: "[S] 550 mm class main blades"}
  lift_curve_slope:        {value: 5.5, unit: 1/rad, source: "default set: [S] reference sec. 9"}
  servo_gain:              {value: 1.0, unit: rad, source: "default set: [S] K_a normalised to 1 rad per unit input so that the linkage gains below carry the reference's products K_col*K_a, K_lon*K_a, K_lat*K_a"}
  collective_linkage_gain: {value: 0.152, unit: "1", source: "[S] chosen so that the model hovers at the logged mean collective 0.42 (heli trim --params trex550_assumed)"}
  lon_linkage_gain:        {value: 0.12, unit: "1", source: "default set: [S] reference sec. 9: K_lon*K_a = 0.12 rad"}
  lat_linkage_gain:        {value: 0.12, unit: "1", source: "default set: [S] reference sec. 9: K_lat*K_a = 0.12 rad"}
  collective_offset:       {value: 0.0, unit: rad, source: "default set: [S] reference sec. 4.3 flag: offset not stated by Zhou; none, so hover needs delta_col > 0"}
  lon_cyclic_offset:       {value: 0.0, unit: rad, source: "default set: [S] reference sec. 9: theta_lon0 = 0"}
  lat_cyclic_offset:       {value: 0.0, unit: rad, source: "default set: [S] reference sec. 9: theta_lat0 = 0"}
  bell_mixing_gain:        {value: 1.0, unit: "1", source: "[S] flybarless: swash-plate cyclic drives the blades directly"}
  hiller_mixing_gain:      {value: 0.0, unit: "1", source: "flybarless: no stabilizer bar (Hiller gain 0)"}
  rotor_time_constant:     {value: 0.05, unit: s, source: "[S] start value, as the default set"}
  flybar_time_constant:    {value: 0.25, unit: s, source: "default set: [S] reference sec. 9: tau_s = 0.25 s"}
  flap_coupling_lon_lat:   {value: 0.0, unit: 1/s, source: "default set: [S] reference sec. 9: A_bs = 0 (exists in Cai JAHS 2012, Zhou's use unknown)"}
  flap_coupling_lat_lon:   {value: 0.0, unit: 1/s, source: "default set: [S] reference sec. 9: B_as = 0"}
  hub_stiffness:           {value: 54.0, unit: N*m/rad, source: "default set: [S] reference sec. 9: k_beta = 54 (X-Cell value quoted from memory, not verified)"}
  hub_height:              {value: 0.18, unit: m, source: "[S] 550-class helicopter"}
  fuselage_area_x:         {value: 0.10, unit: m^2, source: "default set: [S] reference sec. 9 (X-Cell 60 S_x [V-XCell])"}
  fuselage_area_y:         {value: 0.22, unit: m^2, source: "default set: [S] reference sec. 9 (X-Cell 60 S_y [V-XCell])"}
  fuselage_area_z:         {value: 0.15, unit: m^2, source: "default set: [S] reference sec. 9 (X-Cell 60 S_z [V-XCell])"}
  fin_area:                {value: 0.012, unit: m^2, source: "default set: [S] reference sec. 9"}
  fin_lift_slope:          {value: 2.0, unit: 1/rad, source: "default set: [S] reference sec. 9"}
  fin_arm:                 {value: 0.95, unit: m, source: "default set: [S] reference sec. 9"}
  fin_height:              {value: 0.08, unit: m, source: "default set: [S] reference sec. 9"}
  tail_induced_velocity:   {value: 0.0, unit: m/s, source: "default set: [S] reference sec. 4.6 option: v_it = 0 (no tail rotor modelled; AVCS yaw channel)"}
  yaw_damping:             {value: -1.0, unit: 1/s, source: "default set: [S] reference sec. 9: N_r = -1"}
  yaw_gyro_proportional:   {value: 4.0, unit: 1/s, source: "default set: [S] reference sec. 9: N_1 = 4"}
  yaw_gyro_integral_gain:  {value: 9.0, unit: 1/s^2, source: "default set: [S] reference sec. 9: N_2 = 9"}
  yaw_rate_command_gain:   {value: 3.0, unit: rad/s, source: "default set: [S] reference sec. 9: K_r = 3 rad/s"}
