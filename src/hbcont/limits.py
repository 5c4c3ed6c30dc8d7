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
