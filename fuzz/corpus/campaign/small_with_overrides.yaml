name: small
scenarios: [../scenarios/hover.yaml]
controllers: [{name: pid}, {name: backstepping}]
samples: 3
seed: 7
sampling: latin_hypercube
dispersions:
  - {key: plant_parameters.mass, distribution: normal, mean: 7.5, standard_deviation: 0.5, min: 6, max: 9}
  - {key: wind.gust.magnitude, distribution: choice, values: [0, 3, 6]}
failure:
  max_position_error_m: 3
#@set
duration_s=5
