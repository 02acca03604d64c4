"""ptsim: vehicle powertrain simulation from Python, on the ptsim C library.

    import ptsim
    v = ptsim.Vehicle.load("data/vehicles/compact_gasoline.yaml", set={"vehicle.mass_kg": 1400})
    r = v.run("udds")                       # the keys of `ptsim run --json`, same names and units
    print(r.fuel_l_per_100km, r.energy.aero_j)
    r = v.run("udds", record=True)          # with the time series as NumPy arrays
    r.series.speed_mps, r.series.fuel_rate_kgps

Every figure comes from the library through the extension ptsim._ptsim; this module names the
options as the CLI does and turns the library's SI results into the CLI's --json keys (the
conversions at the edges: km, L, mpg, kWh). tests/python/test_ptsim.py compares every key with
the CLI's output for the same run. docs/python.md is the reference.
"""

import json
import math
import os
import threading
import time

from . import _ptsim

__all__ = ["Error", "Vehicle", "Cycle", "Result", "Series", "cycles", "fastsim", "coastdown"]

Error = _ptsim.Error
"""A failure: the CLI's one-line message (FILE:LINE:COL: field: what is wrong) as str(e), with
e.field (the field path), e.file, e.line, e.column and e.status (the library's status name)."""

_NAN = float("nan")


def _usage(field, message):
    """An Error for a bad argument, as the CLI's usage errors read."""
    e = Error("%s: %s" % (field, message))
    e.field, e.file, e.line, e.column, e.status = field, "", 0, 0, "PT_ERR_INVALID_ARG"
    return e


def _choice(field, value, choices):
    if value not in choices:
        raise _usage(field, "unknown value '%s' (expected %s)" % (value, ", ".join(choices)))
    return choices.index(value)


# ---- results ---------------------------------------------------------------------------------

class Result:
    """A result: attributes are the keys of the CLI's --json output (nested objects are Results
    too; JSON null is None for text, NaN for numbers). to_dict() gives the plain dict."""

    __slots__ = ("_d", "_make", "series")

    def __init__(self, d=None, make=None, series=None):
        self._d = d
        self._make = make
        self.series = series

    def _dict(self):
        if self._d is None:
            self._d = self._make()
            self._make = None
        return self._d

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            v = self._dict()[name]
        except KeyError:
            raise AttributeError("no key '%s' in this result" % name) from None
        return Result(v) if isinstance(v, dict) else v

    def __getitem__(self, key):
        return self._dict()[key]

    def __contains__(self, key):
        return key in self._dict()

    def keys(self):
        return self._dict().keys()

    def to_dict(self):
        """The result as nested dicts and lists (NumPy arrays as lists)."""
        def plain(v):
            if isinstance(v, dict):
                return {k: plain(x) for k, x in v.items()}
            if hasattr(v, "tolist"):
                return v.tolist()
            if isinstance(v, list):
                return [plain(x) for x in v]
            return v
        return plain(self._dict())

    def to_pandas(self):
        """The time series as a pandas DataFrame (needs pandas; a run with record=True)."""
        if self.series is None:
            raise ValueError("no time series: run with record=True")
        return self.series.to_pandas()

    def __repr__(self):
        return "Result(%s)" % json.dumps(self.to_dict(), default=str)[:400]

    def __dir__(self):
        return list(self._dict().keys()) + ["to_dict", "to_pandas", "series"]


class Series:
    """Time series of one run: one NumPy array per column, in SI units (time_s, speed_mps,
    engine_speed_radps, fuel_rate_kgps, ...; gear is int32, 1-based, 0 = neutral)."""

    def __init__(self, columns):
        self._c = columns

    def __getattr__(self, name):
        try:
            return self._c[name]
        except KeyError:
            raise AttributeError(name) from None

    def __getitem__(self, name):
        return self._c[name]

    def columns(self):
        return list(self._c.keys())

    def __len__(self):
        return len(next(iter(self._c.values()))) if self._c else 0

    def to_dict(self):
        return dict(self._c)

    def to_pandas(self):
        try:
            import pandas
        except ImportError:
            raise ImportError("to_pandas() needs pandas (pip install pandas, or apt-get install python3-pandas)") from None
        return pandas.DataFrame(self._c)


# ---- cycles ----------------------------------------------------------------------------------

class Cycle:
    """A driving cycle (speed and grade against time), immutable. Arrays are copies, in SI."""

    __slots__ = ("_c", "_dt")

    def __init__(self, handle):
        self._c = handle
        self._dt = None

    def time_step_max_s(self):
        """The longest time step (the run's time_step_max_s)."""
        if self._dt is None:
            t = self.time_s
            self._dt = float((t[1:] - t[:-1]).max()) if len(t) > 1 else 0.0
        return self._dt

    @property
    def name(self):
        return self._c.name

    def __len__(self):
        return len(self._c)

    def _arrays(self):
        return self._c.arrays()

    @property
    def time_s(self):
        return self._arrays()[0]

    @property
    def speed_mps(self):
        return self._arrays()[1]

    @property
    def grade(self):
        return self._arrays()[2]

    def stats(self):
        """The cycle statistics (the library's pt_cycle_stats, SI names)."""
        return Result(self._c.stats())

    def __repr__(self):
        return "Cycle(%r, %d samples)" % (self.name, len(self))


class _Cycles:
    """ptsim.cycles: the built-in cycles and cycle files."""

    def __init__(self):
        self._cache = {}
        self._lock = threading.Lock()

    def list(self):
        """The names of the built-in cycles (`ptsim cycle list`)."""
        return _ptsim.cycle_names()

    def load(self, source=None, time_s=None, speed_mps=None, grade=None, speed_kmh=None, name="arrays"):
        """A cycle from a built-in name, a CSV file path (time_s and speed_mps, speed_kmh or
        speed_mph, optional grade / grade_pct), or arrays: load(time_s=..., speed_mps=...) (or
        speed_kmh=...), or load((time_s, speed_mps)). Built-in cycles are loaded once and shared."""
        if isinstance(source, Cycle):
            return source
        if isinstance(source, (tuple, list)) and len(source) in (2, 3):
            time_s, speed_mps = source[0], source[1]
            grade = source[2] if len(source) == 3 else None
            source = None
        if source is None:
            if time_s is None or (speed_mps is None and speed_kmh is None):
                raise _usage("cycle", "give a name, a file, or time_s with speed_mps or speed_kmh")
            if speed_mps is None:
                import numpy
                speed_mps = numpy.asarray(speed_kmh, dtype=float) / 3.6
            return Cycle(_ptsim.cycle_from_arrays(time_s, speed_mps, grade, name))
        source = os.fspath(source)
        builtin = not (source.endswith(".csv") or os.path.exists(source))
        if builtin:
            c = self._cache.get(source)
            if c is not None:
                return c
        c = Cycle(_ptsim.cycle_load(source))
        if builtin:
            with self._lock:
                self._cache.setdefault(source, c)
        return c


cycles = _Cycles()


# ---- the native run's figures (the keys of `ptsim run --json`) -------------------------------

_METHODS = ["backward", "forward"]
_FUEL_MODELS = ["map", "willans"]
_POWERTRAINS = ["conventional", "bev", "hybrid"]
_MEE_REASON = "the engine was asked for more than its full load: the work counted was not supplied"
_NO_DISTANCE = "no distance covered: the vehicle did not move"


_SHIFT_NAMES = {}


def _shift_name(shift):
    """The strategy's name as the library prints it (the run's "shift" key)."""
    n = _SHIFT_NAMES.get(shift)
    if n is None:
        n = _SHIFT_NAMES[shift] = _ptsim.shift_strategy_name(_ptsim.shift_strategy_parse(shift))
    return n


def _ratio(a, b):
    return a / b if b > 0.0 else _NAN


def _run_keys(s, head, electric, hybrid, rho):
    """The --json object of `ptsim run` from the library's summary s (SI, the C member names)."""
    km = s["distance_m"] / 1000.0
    mi = s["distance_m"] / _ptsim.M_PER_MILE
    fuel_l = s["fuel_m3"] * 1000.0
    j = _ptsim.J_PER_KWH  # J to kWh as pt_j_to_kwh: a division
    kwh_batt, kwh_wall, kwh_fuel = s["battery_out_j"] / j, s["wall_j"] / j, s["energy.fuel_j"] / j
    gal = s["fuel_m3"] / _ptsim.M3_PER_GALLON_US
    gge = (kwh_fuel + kwh_wall) / _ptsim.KWH_PER_GALLON_GASOLINE_EQ
    moved = s["distance_m"] > 0.0
    n = _NAN
    o = dict(head)
    o["distance_km"] = km
    o["target_distance_km"] = s["target_distance_m"] / 1000.0
    o["duration_s"] = s["duration_s"]
    o["fuel_kg"] = s["fuel_kg"]
    o["fuel_l"] = fuel_l
    o["per_distance_null_reason"] = None if moved else _NO_DISTANCE
    o["fuel_l_per_100km"] = n if not moved else 0.0 if electric else _ratio(100.0 * fuel_l, km)
    o["co2_g_per_km"] = n if not moved else 0.0 if electric else _ratio(1000.0 * s["co2_kg"], km)
    o["mpg_us"] = _ratio(mi, gal) if moved else n
    o["mpgge"] = _ratio(mi, gge) if moved else n
    o["battery_kwh_per_km"] = n if not moved else _ratio(kwh_batt, km) if electric else 0.0
    o["battery_kwh_per_mi"] = n if not moved else _ratio(kwh_batt, mi) if electric else 0.0
    o["wall_kwh_per_100km"] = n if not moved else _ratio(100.0 * kwh_wall, km) if electric else 0.0
    o["range_km"] = s["range_m"] / 1000.0 if moved or not electric else n
    for k in ("soc_start", "soc_end", "trace_miss_max_mps", "trace_miss_steps", "above_full_load_steps",
              "fuel_map_out_of_range", "motor_map_out_of_range", "shifts", "shift_loss_j", "shift_unpaid_j",
              "converter_loss_j", "lockup_share", "engine_on_s", "fuel_cutoff_s", "idle_s",
              "accessory_unserved_j", "mean_engine_efficiency"):
        o[k] = s[k]
    mee = s["mean_engine_efficiency"]
    o["mean_engine_efficiency_null_reason"] = (None if math.isfinite(mee) or not s["energy.fuel_j"] > 0.0
                                               else _MEE_REASON)
    e = {}
    for k in ("fuel_j", "battery_j", "aero_j", "rolling_j", "grade_j", "kinetic_j", "braking_j", "driveline_loss_j",
              "engine_loss_j", "motor_loss_j", "battery_loss_j", "accessory_j", "regen_j"):
        e[k] = s["energy." + k]
    if hybrid:
        e["generator_loss_j"] = s["energy.generator_loss_j"]
        e["power_circulation_j"] = s["power_circulation_j"]
    e["residual_j"] = s["energy.residual_j"]
    o["energy"] = e
    o["tractive"] = {
        "positive_kwh_per_100km": s["tractive.positive_j_per_m"] / j * 1e5,
        "negative_kwh_per_100km": s["tractive.negative_j_per_m"] / j * 1e5,
        "braking_j": s["tractive.braking_j"],
        "share_aero": s["tractive.share_aero"],
        "share_rolling": s["tractive.share_rolling"],
        "share_grade": s["tractive.share_grade"],
        "share_kinetic": s["tractive.share_kinetic"],
    }
    if hybrid:
        scf = s["soc_corrected_fuel_kg"]
        o["soc_corrected_fuel_kg"] = scf
        o["soc_corrected_fuel_l_per_100km"] = scf / rho * 1e3 / km * 100.0 if km > 0.0 else n
        o["engine_starts"] = s["engine_starts"]
        o["electric_drive_fraction"] = _ratio(s["electric_drive_s"], s["traction_s"])
        o["regen_recovered_j"] = s["regen_recovered_j"]
        o["ecms_equivalence"] = s["ecms_equivalence"]
    return o


# ---- vehicles --------------------------------------------------------------------------------

def _set_text(key, value):
    """One --set override from a Python value: lists as [a,b], booleans as true/false."""
    if isinstance(value, bool):
        v = "true" if value else "false"
    elif isinstance(value, (list, tuple)):
        v = "[" + ",".join(_set_text("", x)[1:] for x in value) + "]"
    elif isinstance(value, float):
        v = repr(value)
    else:
        v = str(value)
    return "%s=%s" % (key, v)


def _overrides(set):
    if not set:
        return None
    if isinstance(set, dict):
        return [_set_text(k, v) for k, v in set.items()]
    return [str(x) for x in set]  # already "key=value" strings


class Vehicle:
    """A vehicle (a vehicle file, with overrides): an immutable model, safe to share between
    threads. Run set-ups are cached per option set; runs release the GIL."""

    def __init__(self, model, source):
        self._m = model
        self._source = source
        self._info = model.info()
        self._drives = {}
        self._fastsim = None

    @classmethod
    def load(cls, path, set=None):
        """Loads a vehicle file (YAML). set: {"key.path": value} overrides (the CLI's --set)."""
        path = os.fspath(path)
        return cls(_ptsim.load(path, _overrides(set)), path)

    @classmethod
    def from_dict(cls, d, set=None, base_dir=".", source="<dict>"):
        """A vehicle from a dict shaped like the vehicle file (docs/vehicle-format.md); map file
        paths are relative to base_dir."""
        text = json.dumps(d)  # JSON is YAML: the file's own parser reads it, with its messages
        return cls(_ptsim.parse(text, source, os.fspath(base_dir), _overrides(set)), source)

    @classmethod
    def from_yaml(cls, text, set=None, base_dir=".", source="<text>"):
        """A vehicle from the text of a vehicle file."""
        return cls(_ptsim.parse(text, source, os.fspath(base_dir), _overrides(set)), source)

    def with_values(self, values):
        """A new Vehicle with numeric keys changed ({"vehicle.mass_kg": 1500,
        "transmission.gear_ratios[4]": 0.75}, in the file's units), built from this one's
        description without reading the file again: the fast form for parameter studies (the
        same key table as set= and the CLI's --set; text and file keys need set=)."""
        return Vehicle(self._m.derive(dict(values)), self._source)

    @property
    def name(self):
        return self._info["name"]

    @property
    def info(self):
        """What the model is: name, powertrain, architecture, road-load coefficients, gears."""
        return Result(dict(self._info))

    def __repr__(self):
        return "Vehicle(%r)" % self.name

    # runs
    def drive(self, method="backward", shift="default", fuel_model="map", controller="rules", ecms_s=0.0,
              torque_reserve=0.1, upshift_rpm=0.0, downshift_rpm=0.0, start_stop=False, fuel_cutoff=True,
              accessory_w=None, trace_tolerance_mps=None, willans_efficiency=0.0):
        """The run set-up for these options (cached): the options of `ptsim run`."""
        key = (method, shift, fuel_model, controller, ecms_s, torque_reserve, upshift_rpm, downshift_rpm,
               start_stop, fuel_cutoff, accessory_w, trace_tolerance_mps, willans_efficiency)
        d = self._drives.get(key)
        if d is not None:
            return d
        m = _choice("method", method, _METHODS)
        f = _choice("fuel_model", fuel_model, _FUEL_MODELS)
        s = _ptsim.shift_strategy_parse(shift)
        if s < 0:
            raise _usage("shift", "unknown strategy '%s' (expected speed, engine_speed, load, economy, efcc or agc)"
                         % shift)
        c = _ptsim.energy_control_parse(controller)
        if c < 0:
            raise _usage("controller", "unknown controller '%s' (expected rules or ecms)" % controller)
        if not (0.0 <= torque_reserve < 1.0):
            raise _usage("torque_reserve", "must be a fraction (got %g, expected 0 <= F < 1)" % torque_reserve)
        if accessory_w is not None and accessory_w < 0.0:
            raise _usage("accessory_w", "must not be negative (got %g)" % accessory_w)
        rpm = math.pi / 30.0
        d = _ptsim.Drive(self._m, m, f, s, c, float(ecms_s), float(torque_reserve), upshift_rpm * rpm,
                         downshift_rpm * rpm, int(bool(start_stop)), int(bool(fuel_cutoff)),
                         -1.0 if accessory_w is None else float(accessory_w),
                         0.0 if trace_tolerance_mps is None else float(trace_tolerance_mps),
                         float(willans_efficiency))
        self._drives[key] = d
        return d

    def run(self, cycle, method="backward", model="native", shift="default", record=False, **options):
        """Drives the cycle (a built-in name, a CSV path, a Cycle, or (time_s, speed_mps)
        arrays): the keys of `ptsim run --json` (model="fastsim": of `ptsim run --model
        fastsim --json`, see docs/python.md for the keys it has). record=True adds
        result.series, the time series as NumPy arrays. options: fuel_model, controller, ecms_s,
        torque_reserve, upshift_rpm, downshift_rpm, start_stop, fuel_cutoff, accessory_w,
        trace_tolerance_mps, willans_efficiency (the CLI's options, same meaning)."""
        c = cycle if isinstance(cycle, Cycle) else cycles.load(cycle)
        if model == "fastsim":
            init_soc = options.pop("init_soc", None)
            if options or shift != "default" or method != "backward":
                raise _usage("model", "fastsim takes init_soc and record, and no method, shift or native options")
            return self._fastsim_model().run(c, init_soc=init_soc, vehicle=self.name, record=record)
        if model != "native":
            raise _usage("model", "unknown model '%s' (expected native or fastsim)" % model)
        d = self.drive(method, shift, **options)
        summary, samples = d.run(c._c, record)
        info = self._info
        hybrid = info["powertrain"] == 2
        electric = d.is_electric()

        def make():
            s = dict(zip(_ptsim.SUMMARY_KEYS, summary))
            head = {"vehicle": info["name"], "cycle": c.name, "model": "native", "method": method,
                    "powertrain": "hybrid" if hybrid else "bev" if electric else "conventional",
                    "shift": _shift_name(shift)}
            if hybrid:
                head["architecture"] = info["architecture"]
                head["controller"] = options.get("controller", "rules")
            o = _run_keys(s, head, electric, hybrid, info["fuel_density_kg_per_m3"])
            o["time_step_max_s"] = c.time_step_max_s()
            return o
        return Result(None, make, Series(samples) if samples is not None else None)

    def fastsim_label(self):
        """FASTSim's label procedure (udds and hwfet, EPA adjustment, 55/45 combined) on the
        vehicle's fastsim: section: pt_fastsim_label's figures (lab_/adj_ city, highway and
        combined mpgge and kWh/mi, range_mi, utility_factor, ...)."""
        return self._fastsim_model().label()

    def _fastsim_model(self):
        if self._fastsim is None:
            self._fastsim = fastsim.Model(self._m.fastsim())
        return self._fastsim

    def perf(self, mode="wot", power_w=None, torque_nm=None, grade_pct=0.0, shift="max-speed"):
        """Longitudinal performance (`ptsim perf --json`, modes wot, cpp and ctp): the keys listed
        in docs/python.md, same names and units."""
        mo = _choice("mode", mode, ["wot", "cpp", "ctp"])
        sr = _choice("shift", shift, ["max-speed", "best"])
        if power_w is not None and mode != "cpp":
            raise _usage("power_w", "is not used by mode %s (only cpp)" % mode)
        if torque_nm is not None and mode != "ctp":
            raise _usage("torque_nm", "is not used by mode %s (only ctp)" % mode)
        r = self._m.perf(mo, float(power_w or 0.0), float(torque_nm or 0.0), grade_pct / 100.0, sr)
        kmh = 3.6
        geared = r["geared"]
        o = {"mode": mode, "shift_rule": shift, "v0_kmh": 0.0}
        for k in ("t_0_100_kmh_s", "t_0_60_mph_s", "t_0_400_m_s", "t_0_1000_m_s", "t_80_120_kmh_s"):
            o[k] = r[k]
        o["speed_at_400_m_kmh"] = r["speed_at_400_m_mps"] * kmh
        o["v_max_kmh"] = r["v_max_mps"] * kmh
        o["v_max_gear"] = r["v_max_gear"] + 1 if geared else 0
        o["v_max_by_gear_kmh"] = (r["v_max_gear_mps"] * kmh if geared else r["v_max_gear_mps"][:0])
        o["shift_speeds_kmh"] = r["shift_speeds_mps"] * kmh
        o["gradeability_pct"] = 100.0 * r["gradeability_max"]
        o["gradeability_by_gear_pct"] = 100.0 * r["gradeability_gear"]
        o["startability_pct"] = 100.0 * r["startability"]
        o["launch_lockup_s"] = r["launch_lockup_time_s"]
        o["shifts"] = r["n_shifts"]
        o["shift_interruption_s"] = r["shift_interruption_s"]
        o["t_end_s"] = r["t_end_s"]
        o["v_end_kmh"] = r["v_end_mps"] * kmh
        o["distance_m"] = r["x_end_m"]
        return Result(o)

    def roadload(self, speed_kmh=None, grade_pct=0.0, max_kmh=200.0):
        """Resistive forces (`ptsim roadload --json`): at one speed, or over 21 speeds from 0 to
        max_kmh (arrays)."""
        import numpy
        info = self._info
        o = {}
        if speed_kmh is not None:
            o["speed_kmh"] = float(speed_kmh)
        o["rolling_model"] = info["rolling_model"]
        o["grade_pct"] = float(grade_pct)
        if speed_kmh is not None:
            f = self._m.road_forces([speed_kmh / 3.6], grade_pct / 100.0)
            for k, a in zip(("rolling_n", "aero_n", "grade_n", "total_n", "power_w"), f):
                o[k] = float(a[0])
        for k in ("a_n", "b_n_per_mps", "c_n_per_mps2"):
            o[k] = info[k]
        if speed_kmh is None:
            sp = max_kmh * numpy.arange(21) / 20
            f = self._m.road_forces(sp / 3.6, grade_pct / 100.0)
            o["speed_kmh"] = sp
            for k, a in zip(("rolling_n", "aero_n", "grade_n", "total_n", "power_w"), f):
                o[k] = a
        return Result(o)

    def road_forces(self, speed_mps, grade=0.0):
        """Road-load forces at speeds (array, m/s) and a grade (rise/run): a dict of arrays."""
        f = self._m.road_forces(speed_mps, grade)
        return dict(zip(("rolling_n", "aero_n", "grade_n", "total_n", "power_w"), f))

    # engine and coast-down
    def full_load(self):
        """The engine's full-load curve: (speed_radps, torque_nm) arrays, or None without one."""
        return self._m.full_load()

    def fuel_map(self):
        """The engine's fuel map: (speed_radps, torque_nm, fuel_rate_kgps[speed, torque]), or None."""
        return self._m.fuel_map()

    def coastdown(self, from_kmh=120.0, to_kmh=5.0, grade_pct=0.0, sample_dt_s=0.5):
        """A simulated coast-down in neutral (`ptsim coastdown`): Series of time_s, speed_mps,
        distance_m."""
        t, v, x = self._m.coastdown(from_kmh / 3.6, to_kmh / 3.6, grade_pct / 100.0, sample_dt_s)
        return Series({"time_s": t, "speed_mps": v, "distance_m": x})


class _Coastdown:
    """ptsim.coastdown: fitting A, B, C to a measured coast-down."""

    def fit(self, time_s, speed_mps, mass_kg, fit_b=True, gravity_mps2=9.81, air_density_kg_m3=1.225):
        """Fits F = A + B v + C v^2 to speed against time with m dv/dt = -F(v) (the library's
        pt_coastdown_fit_data; mass_kg is the effective mass). Returns a_n, b_n_per_mps,
        c_n_per_mps2, their standard errors sd_*, rms_residual_mps, f0, f2_s2_per_m2, cda_m2,
        iterations, rcond."""
        return Result(_ptsim.coastdown_fit(time_s, speed_mps, float(mass_kg), bool(fit_b), float(gravity_mps2),
                                           float(air_density_kg_m3)))


coastdown = _Coastdown()


# ---- FASTSim ---------------------------------------------------------------------------------

def _fastsim_keys(r, vehicle, cycle):
    """The keys of `ptsim run --model fastsim --json` that come from the result alone."""
    o = {"model": "fastsim", "vehicle": vehicle, "powertrain": r["powertrain"], "cycle": cycle,
         "distance_km": r["distance_m"] / 1000.0, "distance_mi": r["distance_mi"], "duration_s": r["duration_s"],
         "fuel_kwh": r["fuel_j"] / _ptsim.J_PER_KWH}
    moved = r["distance_m"] > 0.0
    o["per_distance_null_reason"] = None if moved else _NO_DISTANCE
    o["mpgge"] = r["mpgge"] if moved else _NAN
    o["battery_kwh_per_mi"] = r["battery_kwh_per_mi"] if moved else _NAN
    o["soc_start"], o["soc_end"] = r["soc_start"], r["soc_end"]
    if r["powertrain"] in ("hev", "phev"):
        o["charge_balance_runs"] = r["charge_balance_runs"]
        o["soc_corrected_mpgge"] = r["soc_corrected_mpgge"] if moved else _NAN
    o["trace_miss_max_mps"] = r["trace_miss_max_mps"]
    o["trace_miss_steps"] = r["trace_miss_steps"]
    o["trace_miss_distance_frac"] = r["trace_miss_dist_frac"]
    o["trace_miss"] = bool(r["trace_miss"])
    o["energy"] = {"aero_j": r["drag_j"], "rolling_j": r["rolling_j"], "grade_j": r["ascent_j"],
                   "braking_j": r["friction_brake_j"], "driveline_loss_j": r["trans_loss_j"],
                   "engine_loss_j": r["fc_loss_j"], "motor_loss_j": r["mc_loss_j"], "battery_loss_j": r["ess_loss_j"],
                   "accessory_j": r["aux_j"], "regen_j": r["regen_j"], "wheel_inertia_j": r["wheel_inertia_j"],
                   "fuel_j": r["fuel_j"], "battery_j": r["ess_dischg_j"], "kinetic_j": r["ke_j"],
                   "audit_error": r["energy_audit_error"]}
    return o


class _FastsimModel:
    """FASTSim's 1-s model of one vehicle (docs/fastsim.md); runs release the GIL."""

    def __init__(self, handle, name=""):
        self._f = handle
        self.name = name

    def run(self, cycle, init_soc=None, vehicle=None, record=False):
        """Runs a cycle: the keys of `ptsim run --model fastsim --json` that the result gives
        (docs/python.md), plus .raw (pt_fastsim_result's names); record=True adds .series, the
        steps 1..n-1 (pt_fastsim_step: speed_mps, fc_out_w, fc_in_w, mc_elec_w, soc, ...)."""
        c = cycle if isinstance(cycle, Cycle) else cycles.load(cycle)
        r, steps = self._f.run(c._c, _NAN if init_soc is None else float(init_soc), bool(record))
        o = _fastsim_keys(r, vehicle if vehicle is not None else self.name, c.name)
        o["raw"] = r
        return Result(o, series=Series(steps) if steps is not None else None)

    def label(self):
        """FASTSim's label procedure over udds and hwfet (pt_fastsim_label's figures)."""
        return Result(self._f.label(cycles.load("udds")._c, cycles.load("hwfet")._c))


class _Fastsim:
    """ptsim.fastsim: FASTSim databases, vehicles and the fleet."""

    Model = _FastsimModel
    BATCH_CYCLES = ("udds", "hwfet", "us06")

    def database(self, path):
        """Opens a FASTSim vehicle database (FASTSim_py_veh_db.csv)."""
        return _ptsim.fastsim_db_load(os.fspath(path))

    def _db(self, db):
        return db if hasattr(db, "rows") else self.database(db)

    def import_vehicle(self, db, id):
        """The vehicle of Selection id in the database, as `ptsim import fastsim DB --id ID`
        writes it: a Vehicle (native keys where they map, and the fastsim: section)."""
        d = self._db(db)
        text, info = d.vehicle_yaml(int(id))
        return Vehicle.from_yaml(text, source="fastsim_%d.yaml" % int(id))

    def batch(self, db, jobs=2, cycles_=None):
        """The whole fleet (`ptsim fastsim batch --json`): every vehicle of the database over
        udds, hwfet and us06 on `jobs` threads. Returns the keys of the CLI's output: database,
        jobs, vehicles, simulated, runs, failed_runs, wall_s, results (id, name, powertrain,
        cycle, distance_mi, mpgge, battery_kwh_per_mi, trace_miss, trace_miss_max_mps) and
        skipped (id, name, reason)."""
        from concurrent.futures import ThreadPoolExecutor
        path = db if isinstance(db, (str, os.PathLike)) else None
        d = self._db(db)
        names = self.BATCH_CYCLES if cycles_ is None else tuple(cycles_)
        cyc = [cycles.load(n)._c for n in names]
        rows = d.rows()
        models, skipped = [], []
        for r, (vid, vname) in enumerate(rows):
            try:
                m = d.model(r)
            except Error as e:
                skipped.append({"id": vid, "name": vname, "reason": str(e)})
                continue
            if isinstance(m, str):
                skipped.append({"id": vid, "name": vname, "reason": m})
                continue
            models.append((vid, vname, m))
        items = [(k, j) for k in range(len(models)) for j in range(len(cyc))]

        def one(item):
            k, j = item
            try:
                return models[k][2].run(cyc[j])[0]
            except Error:
                return None
        t0 = time.perf_counter()
        if jobs > 1:
            with ThreadPoolExecutor(max_workers=int(jobs)) as ex:
                out = list(ex.map(one, items))
        else:
            out = [one(it) for it in items]
        wall = time.perf_counter() - t0
        results = []
        failed = 0
        for (k, j), r in zip(items, out):
            if r is None:
                failed += 1
                continue
            vid, vname, _ = models[k]
            results.append({"id": vid, "name": vname, "powertrain": r["powertrain"], "cycle": names[j],
                            "distance_mi": r["distance_mi"], "mpgge": r["mpgge"],
                            "battery_kwh_per_mi": r["battery_kwh_per_mi"], "trace_miss": bool(r["trace_miss"]),
                            "trace_miss_max_mps": r["trace_miss_max_mps"]})
        return Result({"database": os.fspath(path) if path is not None else "", "jobs": int(jobs),
                       "vehicles": len(rows), "simulated": len(models), "runs": len(items), "failed_runs": failed,
                       "wall_s": wall, "results": results, "skipped": skipped})


fastsim = _Fastsim()
