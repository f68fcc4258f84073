"""What every postprocessing script shares: reading a livebridge run,
running livebridge, the paper's cylinder model and the paper's numbers.

Readers (each takes a run directory or the file itself):

    read_timeseries(path)         timeseries.csv: {column: numpy array}, an
                                  empty cell is NaN
    read_summary(path)            summary.json (a dict; null is None)
    read_solver_statistics(path)  solver_statistics.json
    read_run_info(path)           run_info.json (version, command line, ...)
    read_parameters(path)         parameters.prm: a Parameters, values by
                                  "Section/Name" path
    Run(directory)                all of a run's files, read when first used,
                                  with its biology and cylinder model

Running livebridge:

    find_livebridge(path=None)    the executable: path, else $LIVEBRIDGE, else
                                  build/livebridge of this repository
    run_livebridge(prm, output, sets=..., np=1, ...)

The cylinder model (the paper's eq. 2, as the C++ CylinderModel):
Biology, CylinderModel, critical_gap, critical_aggregate_radius,
fitted_slope, thinning_velocity.

Errors: RunFileError (a run file is missing or malformed), LivebridgeError
(the executable is missing, or a run failed: returncode, message).
"""
import csv
import json
import math
import os
import subprocess
from typing import NamedTuple

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PRM_DIR = os.path.join(ROOT, "prm")

# ---------------------------------------------------------------------------
# The paper's numbers (Kärki et al., "Living capillary bridges"), each once.

#: Cell doubling time t_d [h] the paper's model uses (Fig. 4b caption).
DOUBLING_TIME_H = 18.0
#: Range of doubling times quoted for S180 cells [h] (text on Fig. 2e).
DOUBLING_TIME_RANGE_H = (16.0, 30.0)
#: Cell radius R_cell [µm] (text on Fig. 2e).
CELL_RADIUS_UM = 7.0
#: Proliferation depth lambda = 3 x 2 R_cell = 42 µm (text on eq. 2).
PROLIFERATION_DEPTH_UM = 3 * 2 * CELL_RADIUS_UM
#: Film (monolayer) thickness h [µm]: one cell layer, 2 R_cell = 14 µm
#: (the paper's simulation section, text on Fig. 5g).
FILM_THICKNESS_UM = 14.0
#: Spreading velocity v_s during the early phase [µm/h] (Fig. 2c).
EARLY_SPREADING_VELOCITY_UM_PER_H = 14.0
#: Spreading velocity v_s after the early phase [µm/h] (Fig. 2d, Fig. 3d).
SPREADING_VELOCITY_UM_PER_H = 20.0
#: Duration of the early spreading phase [h] (text on Fig. 2c,d).
EARLY_PHASE_DURATION_H = 10.0
#: Critical radius R1* two hours before rupture [µm]: 55 +- 11 (text on
#: Fig. 3f).
R1_STAR_UM = 55.0
R1_STAR_SPREAD_UM = 11.0
#: How long before rupture R1* is measured [h] (text on Fig. 3f).
R1_STAR_LEAD_H = 2.0
#: Bridges ruptured only for R0 <= 100 µm (text on Fig. 3d,e; Table S1) ...
RUPTURE_MAX_R0_UM = 100.0
#: ... of the aggregate radii tried, R0 = 50-200 µm (section "Preparation
#: of living capillary bridges", Fig. 1) ...
AGGREGATE_RADIUS_RANGE_UM = (50.0, 200.0)
#: ... at compression ratios C = 0.3-0.4 (the same section).
COMPRESSION_RATIO_RANGE = (0.3, 0.4)
#: Large bridges are quasi-static after about 50 h (text on Fig. 2f,g).
QUASI_STATIC_AFTER_H = 50.0
#: A bridge pulled apart tears at a gap of about 2 b (text on Fig. 2i).
TEARING_GAP_OVER_B = 2.0


# ---------------------------------------------------------------------------
# Errors

class RunFileError(Exception):
    """A run file is missing, unreadable or malformed."""


class LivebridgeError(Exception):
    """livebridge is missing, or a run failed.

    returncode: the exit code (2: bad input, 1: the run failed, None: not
    run or timed out); message: the last line livebridge wrote on stderr.
    str(): "exit N: message".
    """

    def __init__(self, message, returncode=None):
        super().__init__(message)
        self.returncode = returncode
        self.message = message

    def __str__(self):
        if self.returncode is None:
            return self.message
        return "exit %d: %s" % (self.returncode, self.message)


# ---------------------------------------------------------------------------
# Readers

def _run_file(path, name):
    """path itself if it is a file, else path/name."""
    return path if os.path.isfile(path) else os.path.join(path, name)


def _open(path):
    if not os.path.isfile(path):
        raise RunFileError("%s: no such file" % path)
    try:
        return open(path, newline="", encoding="utf-8")
    except OSError as e:
        raise RunFileError("%s: cannot read: %s" % (path, e))


def read_timeseries(path, required=("t_h",)):
    """timeseries.csv of a run (directory or file) as {column: numpy array}.

    Columns are found by name; an empty cell (not computed at this level) is
    NaN. Raises RunFileError if a column of `required` is missing, a row has
    the wrong number of fields, a cell is not a number, or there are no rows.
    """
    path = _run_file(path, "timeseries.csv")
    with _open(path) as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise RunFileError("%s: no data rows" % path)
    header = [h.strip() for h in rows[0]]
    for column in required:
        if column not in header:
            raise RunFileError("%s: no column '%s'" % (path, column))
    columns = {h: [] for h in header}
    for line, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise RunFileError("%s:%d: %d fields, header has %d" %
                               (path, line, len(row), len(header)))
        for h, cell in zip(header, row):
            cell = cell.strip()
            try:
                columns[h].append(float(cell) if cell else math.nan)
            except ValueError:
                raise RunFileError("%s:%d: column %s: not a number: '%s'" %
                                   (path, line, h, cell))
    return {h: np.array(v, dtype=float) for h, v in columns.items()}


def _read_json(path, name, required=()):
    path = _run_file(path, name)
    with _open(path) as f:
        try:
            data = json.load(f)
        except ValueError as e:
            raise RunFileError("%s: not JSON: %s" % (path, e))
    if not isinstance(data, dict):
        raise RunFileError("%s: not a JSON object" % path)
    for key in required:
        if key not in data:
            raise RunFileError("%s: no key '%s'" % (path, key))
    return data


def read_summary(path, required=("level", "R0_um", "b_um", "ruptured")):
    """summary.json of a run (directory or file) as a dict."""
    return _read_json(path, "summary.json", required)


def read_solver_statistics(path):
    """solver_statistics.json of a phase-field run as a dict."""
    return _read_json(path, "solver_statistics.json")


def read_run_info(path):
    """run_info.json: version, command_line, parameter_file, ranks,
    start_time."""
    return _read_json(path, "run_info.json", ("version", "command_line"))


class Parameters:
    """The parameters of a deal.II parameter file, by "Section/Name" path
    (nested sections joined by '/', as livebridge's --set).

    Values are the strings of the file; get(path, type) converts them, and
    raises RunFileError naming the file when the path is not there.
    """

    def __init__(self, values, source="<string>"):
        self.values = dict(values)
        self.source = source

    def __contains__(self, path):
        return path in self.values

    def __getitem__(self, path):
        return self.get(path)

    def get(self, path, type=str):
        if path not in self.values:
            raise RunFileError("%s: no parameter %s" % (self.source, path))
        text = self.values[path]
        if type is bool:
            if text.lower() in ("true", "yes", "1"):
                return True
            if text.lower() in ("false", "no", "0"):
                return False
            raise RunFileError("%s: %s = %s: not a boolean" %
                               (self.source, path, text))
        try:
            return type(text)
        except ValueError:
            raise RunFileError("%s: %s = %s: not a %s" %
                               (self.source, path, text, type.__name__))

    def float(self, path):
        return self.get(path, float)


def parse_parameters(text, source="<string>"):
    """Parse deal.II parameter-file text: `subsection NAME` ... `end`,
    `set NAME = VALUE`, `#` comments (`\\#` is a literal #), a trailing `\\`
    continuing a line, and `include FILE` (relative to the file's
    directory)."""
    values, sections = {}, []
    lines = text.splitlines()
    number = 0
    while number < len(lines):
        line, first = lines[number], number + 1
        number += 1
        while line.rstrip().endswith("\\") and number < len(lines):
            line = line.rstrip()[:-1] + " " + lines[number].lstrip()
            number += 1
        hash_at = 0
        while True:
            hash_at = line.find("#", hash_at)
            if hash_at <= 0 or line[hash_at - 1] != "\\":
                break
            hash_at += 1
        if hash_at >= 0:
            line = line[:hash_at]
        line = line.replace("\\#", "#").strip()
        if not line:
            continue
        keyword, _, rest = line.partition(" ")
        rest = " ".join(rest.split())
        where = "%s:%d" % (source, first)
        if keyword == "subsection" and rest:
            sections.append(rest)
        elif keyword == "end" and not rest:
            if not sections:
                raise RunFileError("%s: 'end' without a subsection" % where)
            sections.pop()
        elif keyword == "set" and "=" in rest:
            name, _, value = rest.partition("=")
            values["/".join(sections + [name.strip()])] = value.strip()
        elif keyword == "include" and rest:
            included = os.path.join(os.path.dirname(source), rest)
            with _open(included) as f:
                inner = parse_parameters(f.read(), included).values
            prefix = "/".join(sections)
            values.update({(prefix + "/" if prefix else "") + k: v
                           for k, v in inner.items()})
        else:
            raise RunFileError("%s: cannot parse: %s" % (where, line))
    if sections:
        raise RunFileError("%s: subsection %s is not closed by 'end'" %
                           (source, "/".join(sections)))
    return Parameters(values, source)


def read_parameters(path):
    """parameters.prm of a run (directory), or any .prm file."""
    path = _run_file(path, "parameters.prm")
    with _open(path) as f:
        return parse_parameters(f.read(), path)


# ---------------------------------------------------------------------------
# The cylinder model: the paper's eq. (2), as src/cylinder_model.cc

class Biology(NamedTuple):
    """Biology of a run (units µm, h); the defaults are livebridge's (the
    paper's values, eq. 2 with a constant v_s: no early phase)."""
    doubling_time: float = DOUBLING_TIME_H
    proliferation_depth: float = PROLIFERATION_DEPTH_UM
    film_thickness: float = FILM_THICKNESS_UM
    spreading_velocity: float = SPREADING_VELOCITY_UM_PER_H
    early_spreading_velocity: float = EARLY_SPREADING_VELOCITY_UM_PER_H
    early_phase_duration: float = 0.0

    #: parameter path of each field
    PRM_NAMES = {
        "doubling_time": "Biology/Doubling time",
        "proliferation_depth": "Biology/Proliferation depth",
        "film_thickness": "Biology/Film thickness",
        "spreading_velocity": "Biology/Spreading velocity",
        "early_spreading_velocity": "Biology/Early spreading velocity",
        "early_phase_duration": "Biology/Early phase duration",
    }

    @classmethod
    def from_parameters(cls, parameters):
        """The biology of a Parameters (read_parameters)."""
        return cls(**{field: parameters.float(path)
                      for field, path in cls.PRM_NAMES.items()})

    def sets(self, fields=None):
        """The biology (the given fields, else all) as livebridge --set
        overrides {path: value}."""
        return {self.PRM_NAMES[field]: "%.10g" % getattr(self, field)
                for field in (fields or self.PRM_NAMES)}

    @property
    def growth_rate(self):
        """alpha = 1 / t_d [1/h], as the paper (text on eq. 2) and
        BiologyParameters::growth_rate."""
        return 1.0 / self.doubling_time

    def spreading_velocity_at(self, t):
        """v_s(t) [µm/h]: the early value before early_phase_duration."""
        return np.where(np.asarray(t) < self.early_phase_duration,
                        self.early_spreading_velocity,
                        self.spreading_velocity)

    def describe(self):
        text = ("t_d = %g h, λ = %g µm, h = %g µm, v_s = %g µm/h" %
                (self.doubling_time, self.proliferation_depth,
                 self.film_thickness, self.spreading_velocity))
        if self.early_phase_duration > 0:
            text += " (%g µm/h for %g h)" % (self.early_spreading_velocity,
                                             self.early_phase_duration)
        return text


def cylinder_k(biology, b, spreading_velocity=None):
    """k = alpha lambda - 2 h v_s / b [µm/h] (the paper's eq. 2) at gap b
    (a number or an array), v_s the late one unless given."""
    v_s = (biology.spreading_velocity if spreading_velocity is None
           else spreading_velocity)
    return (biology.growth_rate * biology.proliferation_depth
            - 2.0 * biology.film_thickness * v_s / np.asarray(b, dtype=float))


def critical_gap(biology):
    """b_crit = 2 h v_s / (alpha lambda) [µm], late v_s (the paper's text
    on eq. 2)."""
    return (2.0 * biology.film_thickness * biology.spreading_velocity /
            (biology.growth_rate * biology.proliferation_depth))


def critical_aggregate_radius(biology, C):
    """Smallest R0 with k >= 0 at compression ratio C:
    R0 = h v_s / (alpha lambda (1 - C)) [µm]."""
    return critical_gap(biology) / (2.0 * (1.0 - np.asarray(C)))


class CylinderModel:
    """The bridge as a cylinder of radius R1 and height b (the paper's
    eq. 2): R1(t) = k t + R1(0), k = alpha lambda - 2 h v_s / b,
    R1(0) = sqrt(V0 / (pi b)), V0 = 4/3 pi R0^3; with an early spreading
    phase R1(t) is piecewise linear."""

    def __init__(self, biology, R0, b):
        self.biology, self.R0, self.b = biology, float(R0), float(b)

    def k(self, t=None):
        """dR1/dt [µm/h] at time t; without t, after the early phase."""
        k = cylinder_k(self.biology, self.b, None if t is None
                       else self.biology.spreading_velocity_at(t))
        return float(k) if np.ndim(k) == 0 else k

    @property
    def initial_volume(self):
        return 4.0 / 3.0 * math.pi * self.R0 ** 3

    @property
    def initial_radius(self):
        return math.sqrt(self.initial_volume / (math.pi * self.b))

    def radius(self, t):
        """R1(t) [µm] (the cylinder's, also where it is < 0)."""
        t = np.asarray(t, dtype=float)
        T = self.biology.early_phase_duration
        R1 = (self.initial_radius + self.k(0.0) * np.minimum(t, T)
              + self.k() * np.maximum(0.0, t - T))
        return float(R1) if np.ndim(R1) == 0 else R1

    def rupture_time(self, rupture_radius=0.0):
        """First time R1 reaches rupture_radius [h], None if never."""
        T = self.biology.early_phase_duration
        R_start = self.initial_radius
        if R_start <= rupture_radius:
            return 0.0
        k_early, k_late = self.k(0.0), self.k()
        if T > 0 and k_early < 0 and R_start + k_early * T <= rupture_radius:
            return (rupture_radius - R_start) / k_early
        if k_late >= 0:
            return None
        return T + (rupture_radius - float(self.radius(T))) / k_late


def fitted_slope(t, y, t_min=None, t_max=None):
    """Least-squares slope of y(t) over the finite points with
    t_min <= t <= t_max; NaN with fewer than two distinct times."""
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    keep = np.isfinite(t) & np.isfinite(y)
    if t_min is not None:
        keep &= t >= t_min
    if t_max is not None:
        keep &= t <= t_max * (1 + 1e-12) + 1e-12
    if np.count_nonzero(keep) < 2 or np.ptp(t[keep]) == 0:
        return math.nan
    return float(np.polyfit(t[keep], y[keep], 1)[0])


def fit_window(summary):
    """(t_min, t_max) of summary.json's k_um_per_h: the first half of the
    run if it ruptured, else all of it."""
    if summary.get("ruptured") and summary.get("t_rupture_h") is not None:
        return None, 0.5 * float(summary["t_rupture_h"])
    return None, None


def thinning_velocity(series, summary):
    """k of a run as livebridge's summary k_um_per_h: slope of R1(t),
    over the first half of the run if it ruptured."""
    return fitted_slope(series["t_h"], series["R1_um"], *fit_window(summary))


#: The command-line options of the scripts that set the biology:
#: (flag, Biology field, metavar, meaning).
BIOLOGY_OPTIONS = (
    ("--doubling-time", "doubling_time", "H", "t_d in h, alpha = 1/t_d"),
    ("--proliferation-depth", "proliferation_depth", "UM", "lambda in µm"),
    ("--film-thickness", "film_thickness", "UM", "h in µm"),
    ("--spreading-velocity", "spreading_velocity", "UM_PER_H",
     "v_s in µm/h"),
)


def add_biology_options(parser, default_text):
    """Add the BIOLOGY_OPTIONS to an argparse parser (default None); the
    help says "default: " + default_text % the paper's value."""
    for flag, field, metavar, meaning in BIOLOGY_OPTIONS:
        parser.add_argument(flag, type=float, metavar=metavar,
                            help="%s (default: %s)" % (
                                meaning, default_text
                                % getattr(Biology(), field)))


def biology_options(args, parser):
    """{Biology field: value} of the biology options given; a value <= 0
    (for v_s: < 0) is a parser error."""
    given = {}
    for flag, field, _, _ in BIOLOGY_OPTIONS:
        value = getattr(args, field)
        if value is None:
            continue
        if field == "spreading_velocity" and not value >= 0:
            parser.error("%s must be >= 0" % flag)
        if field != "spreading_velocity" and not value > 0:
            parser.error("%s must be > 0" % flag)
        given[field] = value
    return given


# ---------------------------------------------------------------------------
# One run directory

class Run:
    """A run directory; its files are read when first used.

    summary, series (timeseries.csv), parameters (parameters.prm), info
    (run_info.json), solver_statistics; biology (from parameters.prm) and
    model (the CylinderModel of its R0, b and biology).
    """

    def __init__(self, directory):
        if not os.path.isdir(directory):
            raise RunFileError("%s: no such directory" % directory)
        self.directory = directory
        self._cache = {}

    def _get(self, name, read):
        if name not in self._cache:
            self._cache[name] = read(self.directory)
        return self._cache[name]

    @property
    def summary(self):
        return self._get("summary", read_summary)

    @property
    def series(self):
        return self._get("series", lambda d: read_timeseries(
            d, required=("t_h", "R1_um")))

    @property
    def parameters(self):
        return self._get("parameters", read_parameters)

    @property
    def info(self):
        return self._get("info", read_run_info)

    @property
    def solver_statistics(self):
        return self._get("solver_statistics", read_solver_statistics)

    def has(self, name):
        return os.path.isfile(os.path.join(self.directory, name))

    @property
    def biology(self):
        return Biology.from_parameters(self.parameters)

    @property
    def model(self):
        return CylinderModel(self.biology, self.summary["R0_um"],
                             self.summary["b_um"])


# ---------------------------------------------------------------------------
# Running livebridge

#: Open MPI refuses root and more ranks than cores without these.
MPI_ENVIRONMENT = {
    "OMPI_ALLOW_RUN_AS_ROOT": "1",
    "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
    "OMPI_MCA_rmaps_base_oversubscribe": "1",
}


def find_livebridge(path=None):
    """The livebridge executable: path, else $LIVEBRIDGE, else
    build/livebridge of this repository. Raises LivebridgeError if it is
    not an executable file."""
    where = "given"
    if not path:
        path, where = os.environ.get("LIVEBRIDGE"), "$LIVEBRIDGE"
    if not path:
        path, where = os.path.join(ROOT, "build", "livebridge"), "default"
    path = os.path.abspath(path)
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        raise LivebridgeError(
            "no livebridge executable at %s (%s; build it, or pass "
            "--livebridge PATH or set LIVEBRIDGE)" % (path, where))
    return path


def livebridge_command(prm, output, sets=(), np=1, exe=None):
    """The command line that run_livebridge runs (a list). A rerun into the
    same directory replaces the run it holds (--overwrite)."""
    if isinstance(sets, dict):
        sets = ["%s=%s" % item for item in sets.items()]
    command = ["mpirun", "-np", str(np)] if np > 1 else []
    command.append(find_livebridge(exe))
    for assignment in sets:
        command += ["--set", assignment]
    return command + ["--overwrite", "--output", output, prm]


def run_livebridge(prm, output, sets=(), np=1, exe=None, timeout=None,
                   log=None):
    """Run livebridge on the parameter file prm with --set overrides (a dict or "Section/Name=value" strings) into the
    directory output, on np MPI ranks. stdout goes to the file log as it
    comes, then stderr, if log is given. Returns output; raises LivebridgeError (with the exit code and
    the last stderr line) if the run fails or exceeds timeout seconds."""
    command = livebridge_command(prm, output, sets, np, exe)
    environment = dict(os.environ, **(MPI_ENVIRONMENT if np > 1 else {}))
    log_file = open(log, "w", encoding="utf-8") if log else None
    try:
        process = subprocess.run(
            command, stdout=log_file or subprocess.DEVNULL,
            stderr=subprocess.PIPE, text=True, env=environment,
            timeout=timeout)
    except subprocess.TimeoutExpired:
        raise LivebridgeError("timed out after %g s" % timeout)
    except OSError as e:
        raise LivebridgeError("cannot run %s: %s" % (command[0], e))
    finally:
        if log_file:
            log_file.close()
    if log:
        with open(log, "a", encoding="utf-8") as f:
            f.write(process.stderr)
    if process.returncode != 0:
        lines = process.stderr.strip().splitlines()
        raise LivebridgeError(lines[-1] if lines else "(no message)",
                              process.returncode)
    return output
