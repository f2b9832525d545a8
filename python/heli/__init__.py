"""heli: the nonlinear flight control toolchain for small unmanned helicopters, from Python.

A thin layer over the C++ libraries (docs/python.md): every number is computed by them, as
the `heli` command line computes it.

    import heli
    flight = heli.fly(heli.data_path("scenarios/simulation_1.yaml"), controller="pid")
    flight.summary["rms_position_error_m"], flight.log["north"], flight.log.units["north"]

The model: heli.ParameterSet, heli.Model (derivative, inflow, linearize, trim), heli.modes,
the generated tables heli.STATES, INPUTS, WIND, PARAMETERS (name, unit, description, symbol).
Scenarios and flights: heli.Scenario, heli.fly, heli.derivative_study, heli.controllers,
heli.options.  Campaigns: heli.Campaign, heli.campaign.  Logs and identification:
heli.read_log, heli.log_info, heli.check_log, heli.identify, heli.validate,
heli.freq_response, heli.freq_fit.  Errors: heli.InputError (file, line, key) and
heli.NumericalError, both heli.Error.
"""

import collections

from heli import _heli
from heli._heli import (CAMPAIGN_METRICS, DEFAULT_PARAMETER_SET, Error, InputError, Model, NumericalError,
                        ParameterSet, Scenario, __version__, controllers, data_path, log_info, model_info, modes,
                        options)
from heli._identification import check_log, freq_fit, freq_response, identify, read_log, validate
from heli._simulation import (Campaign, CampaignResult, DivergenceWarning, Flight, campaign, derivative_study, fly,
                              trim)
from heli._tables import Result, Table

Variable = collections.namedtuple("Variable", "name unit description symbol")
Parameter = collections.namedtuple("Parameter", "name unit description symbol allowed")
Signal = collections.namedtuple("Signal", "name unit description")

# The generated model tables (generated/helicopter/model_info.h), in the order of the vectors.
STATES = tuple(Variable(*v) for v in _heli.STATE_TABLE)
INPUTS = tuple(Variable(*v) for v in _heli.INPUT_TABLE)
WIND = tuple(Variable(*v) for v in _heli.WIND_TABLE)
PARAMETERS = tuple(Parameter(*p) for p in _heli.PARAMETER_TABLE)
# The signals a flight log can supply to identification (identification/logs/signals.h).
SIGNALS = tuple(Signal(*s) for s in _heli.SIGNAL_TABLE)

STATE_NAMES = tuple(v.name for v in STATES)
INPUT_NAMES = tuple(v.name for v in INPUTS)
WIND_NAMES = tuple(v.name for v in WIND)
PARAMETER_NAMES = tuple(p.name for p in PARAMETERS)

Model.trim = trim

__all__ = [
    "CAMPAIGN_METRICS", "DEFAULT_PARAMETER_SET", "INPUTS", "INPUT_NAMES", "PARAMETERS", "PARAMETER_NAMES", "SIGNALS",
    "STATES", "STATE_NAMES", "WIND", "WIND_NAMES", "Campaign", "CampaignResult", "DivergenceWarning", "Error",
    "Flight", "InputError", "Model", "NumericalError", "ParameterSet", "Result", "Scenario", "Table", "campaign",
    "check_log", "controllers", "data_path", "derivative_study", "fly", "freq_fit", "freq_response", "identify",
    "log_info", "model_info", "modes", "options", "read_log", "validate", "__version__"
]
