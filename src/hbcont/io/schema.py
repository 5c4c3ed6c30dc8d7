"""The HDF5 schema (``docs/hdf5.md``) as data: what the validating reader checks, and its limits.

Every attribute hbcont reads has a kind (:data:`ROOT_ATTRS`, :data:`BRANCH_ATTRS`,
:data:`CASE_ATTRS`; unknown branch attributes must be scalars), every dataset a data
class and a rank (:data:`POINT_DATASETS`; unknown per-point datasets may be real,
integer, boolean or complex of rank 1 or 2), every table column a data class
(:data:`STRING_COLUMNS` are strings, :data:`INDEX_COLUMNS` integers, the others real
or boolean).  Groups the reader does not know (``/orbits``, sub-groups of a branch other
than the tables) are not opened at all, so a newer writer's additions pass; to read a
new group, add its table here and its reader next to :mod:`hbcont.io.reader`.

The limits cap what reading an untrusted file may cost: the bytes one dataset may
declare, its ratio to the bytes it occupies in the file (compression, or a dataset
that stores nothing and declares gigabytes of fill value), the size and nesting depth
of JSON attributes, and the length of text attributes.
"""
from __future__ import annotations

#: the schema version this hbcont writes and the newest it reads
SCHEMA_VERSION = 1

# ------------------------------------------------------------------ attribute kinds
INT = "int"            # an integer scalar
REAL = "real"          # a real (or integer) scalar, read as float
BOOL = "bool"          # a boolean scalar
STR = "str"            # a short UTF-8 string (at most MAX_STR_CHARS)
TEXT = "text"          # a UTF-8 text (a TOML config, a message), at most MAX_TEXT_BYTES
JSON = "json"          # a JSON text, at most MAX_JSON_BYTES and MAX_JSON_DEPTH deep
SCALAR = "scalar"      # any of int, real, bool, text: an attribute the reader does not know

ROOT_ATTRS = {"hbcont_version": STR, "schema_version": INT, "created": STR, "modified": STR, "config": TEXT,
              "kind": STR}
BRANCH_ATTRS = {"name": TEXT, "kind": STR, "config": TEXT, "termination": STR, "message": TEXT, "harmonics": INT,
                "period": INT, "p": REAL, "q": REAL, "Omega0": REAL, "power_scale": REAL, "hbcont_version": STR,
                "direction": STR, "sweep_step": REAL, "failed_attempts": INT, "json_attrs": JSON, "model": STR,
                "stability": BOOL}
CASE_ATTRS = {"config": TEXT, "status": STR, "error": TEXT, "overrides": JSON, "seconds": REAL}
#: values a string attribute may take
CHOICES = {"direction": ("up", "down"), "status": ("done", "failed")}

# ------------------------------------------------------------------ dataset classes
REAL_DATA = "real"        # float or integer numbers, read as float64
INDEX_DATA = "index"      # integers, read as int64
BOOL_DATA = "bool"        # booleans (h5py's enum over int8)
COMPLEX_DATA = "complex"  # complex numbers (compound {r, i})
STRING_DATA = "string"    # UTF-8 strings (variable or fixed length)

#: per-point datasets of a branch group: name -> (data class, rank); row i belongs to omega[i]
POINT_DATASETS = {"omega": (REAL_DATA, 1), "coefficients": (REAL_DATA, 2), "amplitude": (REAL_DATA, 1),
                  "peak": (REAL_DATA, 1), "E_k": (REAL_DATA, 1), "P_in": (REAL_DATA, 1), "P_a": (REAL_DATA, 1),
                  "P_fluid": (REAL_DATA, 1), "balance": (REAL_DATA, 1), "stable": (BOOL_DATA, 1),
                  "stability_unknown": (BOOL_DATA, 1), "multipliers": (COMPLEX_DATA, 2),
                  "newton_iterations": (REAL_DATA, 1)}
#: data classes and ranks allowed for per-point datasets the reader does not know
OTHER_POINT_CLASSES = (REAL_DATA, BOOL_DATA, COMPLEX_DATA)
OTHER_POINT_RANKS = (1, 2)
#: the special-point tables: sub-groups of 1-D columns of equal length
TABLES = ("folds", "bifurcations", "jumps", "cusps", "landings")
STRING_COLUMNS = ("status", "kind", "cause", "from_kind", "branch")
INDEX_COLUMNS = ("index",)
#: the columns a table with rows must have (the readers and ``hbcont info`` use them)
REQUIRED_COLUMNS = {"folds": ("omega", "amplitude", "index"), "bifurcations": ("omega", "amplitude", "index", "kind"),
                    "cusps": ("param_value", "omega", "amplitude", "status"),
                    "jumps": ("omega_before", "omega_after", "amplitude_before", "amplitude_after", "index", "cause"),
                    "landings": ("omega", "from_kind", "period", "kind", "amplitude", "peak", "E_k", "P_in", "branch",
                                 "index", "branch_index", "omega_landed")}
#: integer columns that are not point indices of this branch (kept as integers)
INT_COLUMNS = ("period", "branch_index")
OTHER_COLUMN_CLASSES = (REAL_DATA, BOOL_DATA, STRING_DATA)

# ------------------------------------------------------------------ limits
#: the most bytes one dataset may declare (the largest legitimate one, multipliers of a
#: 5000-point branch of a ship with 2000 modes, is about 320 MB)
MAX_DATASET_BYTES = 2 ** 30
#: datasets up to this size are read whatever their storage (a few pages of fill value cost nothing)
SMALL_DATASET_BYTES = 2 ** 20
#: declared bytes over bytes stored in the file, at most (hbcont writes uncompressed data: 1)
MAX_COMPRESSION_RATIO = 100
#: the longest text attribute (a TOML config, a message) and JSON attribute [bytes]
MAX_TEXT_BYTES = 2 ** 24
MAX_JSON_BYTES = 2 ** 22
#: the deepest nesting of lists and objects in a JSON attribute
MAX_JSON_DEPTH = 32
#: the longest short string attribute (name, kind, termination) [characters]
MAX_STR_CHARS = 4096
#: the most rows a table column or a branch may have (a 10^7-step continuation)
MAX_ROWS = 10 ** 7

__all__ = ["SCHEMA_VERSION", "ROOT_ATTRS", "BRANCH_ATTRS", "CASE_ATTRS", "POINT_DATASETS", "TABLES",
           "STRING_COLUMNS", "INDEX_COLUMNS", "MAX_DATASET_BYTES", "MAX_COMPRESSION_RATIO", "MAX_JSON_DEPTH"]
