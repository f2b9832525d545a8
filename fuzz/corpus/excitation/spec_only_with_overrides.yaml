# only the excitation
excitation:
  mode: open_loop
  delta_col:
    - {type: "3211", start_s: 0.5, pulse_s: 0.3, amplitude: 0.05}
  delta_ped:
    - {type: doublet, start_s: 2, pulse_s: 0.5, amplitude: 0.1}
#@set
excitation.delta_col[0].amplitude=0.02
