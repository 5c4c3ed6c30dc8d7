"""The ranges every entry point accepts (config, command line, Python API), defined once."""

#: the largest harmonic count H
MAX_HARMONICS = 100
#: hull modes beyond heave and pitch, at most
MAX_ELASTIC_MODES = 2000
#: the largest power-law exponent (isolator p, q; MDOF power laws)
MAX_EXPONENT = 10.0
#: the largest n of period-n orbits
MAX_PERIOD = 12
#: the largest AFT time grid (samples per period)
MAX_TIME_SAMPLES = 2 ** 20
#: the frequency window every entry point accepts (Omega: nondimensional for the ship, the model's own unit else)
MIN_FREQUENCY = 1e-6
MAX_FREQUENCY = 1e6
#: the most grid points of a naive sweep ((omega_max - omega_min) / step)
MAX_SWEEP_POINTS = 10 ** 6
#: the largest continuation step budget (analysis.max_steps, ContinuationOptions.max_steps)
MAX_CONTINUATION_STEPS = 10 ** 7
#: the most forcing cycles of a time-domain ramp (its duration over the forcing period)
MAX_RAMP_WINDOWS = 10 ** 6
#: the deepest nesting of tables and arrays in a config or study file (a section table is level 2)
MAX_NESTING = 16
#: the widest ratio of like quantities of the ship (wave amplitude and wavelength to the hull
#: length, equipment mass to the displacement): beyond it the model's scales overflow
MAX_SCALE_RATIO = 1e12
