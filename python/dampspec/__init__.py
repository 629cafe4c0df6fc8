"""dampspec: libdampspec from Python (objective damper specification: quarter and half car models,
exact piecewise-linear simulation, modes, frequency response, sine sweeps judged per frequency sector).

Each call takes the command line's option names as keywords (``ms=``, ``cs=``, ``rebound=``, ``step=``,
``sweep=``, ...; SI units) and returns the dict the command prints with ``--json``, built by the same C
serialisers, so its numbers are the CLI's to the last bit. Time histories come as numpy arrays in
``result["channels"]`` (one array per channel, sampled at ``result["input"]["rate"]`` from t = 0).

    >>> import dampspec
    >>> m = dampspec.modes(cs=2113.62)
    >>> m["modes"][0]["label"], round(m["modes"][0]["f_n"], 4)
    ('body', 1.1022)

Errors raise dampspec.Error with the library's status, parameter name and one-line message.
"""
import json

import numpy as np

from ._dampspec_ffi import ffi, lib

__all__ = ["Error", "version", "modes", "frf", "simulate", "sweep", "doe", "design"]


class Error(Exception):
    """A libdampspec call failed: .status (the ds_status code), .param (the offending parameter), message."""

    def __init__(self, status, param, message):
        super().__init__(message)
        self.status = status
        self.param = param


def _check(status, err):
    if status != 0:
        raise Error(int(status), ffi.string(err.param).decode(), ffi.string(err.msg).decode())


def version():
    """The loaded library's version, "MAJOR.MINOR.PATCH"."""
    return ffi.string(lib.ds_version(ffi.NULL, ffi.NULL, ffi.NULL)).decode()


def _to_dict(tree):
    """A jansson tree from a ds_json_* serialiser as a Python dict (text as the CLI prints it)."""
    if tree == ffi.NULL:
        raise MemoryError("dampspec: out of memory building the result")
    text = lib.ds_json_dumps(tree, 0)
    lib.json_decref(tree)
    if text == ffi.NULL:
        raise MemoryError("dampspec: out of memory printing the result")
    try:
        return json.loads(ffi.string(text).decode())
    finally:
        lib.free(text)


def _number(x):
    """A float as text that reads back to the same double (the library parses with strtod)."""
    return repr(float(x))


class _Car:
    """Model, vehicle parameters and the damper at every mount, from the CLI's keywords."""

    def __init__(self, model="quarter2", damper=None, cs=None, rebound=None, compression=None, **params):
        self.err = ffi.new("ds_error *")
        kind = ffi.new("ds_model_kind *")
        _check(lib.ds_model_kind_parse(model.encode(), kind, self.err), self.err)
        self.vehicle = vehicle = ffi.new("ds_vehicle *")
        lib.ds_vehicle_default(vehicle, kind[0])
        for name, value in params.items():
            _check(lib.ds_vehicle_set(vehicle, name.encode(), float(value), self.err), self.err)
        self.model = ffi.new("ds_model *")
        _check(lib.ds_model_build(self.model, vehicle, self.err), self.err)
        if sum(x is not None for x in (damper, cs)) + (rebound is not None or compression is not None) > 1:
            raise Error(1, "damper", "give one of damper=SPEC, cs=C or rebound=/compression=")
        if damper is not None:
            spec = damper
        elif rebound is not None or compression is not None:
            sides = []
            if rebound is not None:
                sides.append("rebound:" + str(rebound))
            if compression is not None:
                sides.append("compression:" + str(compression))
            spec = "/".join(sides)
        else:
            spec = _number(2113.62 if cs is None else cs)  # the CLI's default: thesis Table 3.2
        self.dampers = ffi.new("ds_damper[]", lib.DS_MAX_MOUNTS)
        _check(lib.ds_damper_spec_parse(spec.encode(), self.dampers, self.err), self.err)
        for j in range(1, lib.DS_MAX_MOUNTS):
            self.dampers[j] = self.dampers[0]


def _channels(ch):
    """Every channel of a run as a numpy array (copied; the run is freed by the caller)."""
    n = ch.n
    data = np.frombuffer(ffi.buffer(ch.data, ch.n_ch * n * ffi.sizeof("double")), dtype=np.float64)
    out, units = {}, {}
    for c in range(ch.n_ch):
        name = ffi.string(ch.name[c]).decode()
        out[name] = data[c * n:(c + 1) * n].copy()
        units[name] = ffi.string(ch.unit[c]).decode() if ch.unit[c] != ffi.NULL else ""
    return out, units


def _road(err, step=None, ramp=0.0, sweep=None, sweep_law="log", amplitude=None, velocity=None, phase="in"):
    road = ffi.new("ds_road *")
    if (step is None) == (sweep is None):
        raise Error(1, "road", "give step=A (m) or sweep='F0:F1:T' (Hz:Hz:s)")
    if step is not None:
        _check(lib.ds_road_step(road, float(step), float(ramp), err), err)
    else:
        f0, f1, t = (float(x) for x in str(sweep).split(":")) if isinstance(sweep, str) else map(float, sweep)
        if (amplitude is None) == (velocity is None):
            raise Error(1, "amplitude", "a sweep needs amplitude=A (m) or velocity=V (m/s)")
        law = {"log": 0, "linear": 1}[sweep_law]
        alaw, a = (1, velocity) if velocity is not None else (0, amplitude)
        _check(lib.ds_road_sweep(road, f0, f1, t, law, alaw, float(a), err), err)
    if phase not in ("in", "anti"):
        raise Error(1, "phase", "phase must be 'in' or 'anti'")
    road.anti_phase = 1 if phase == "anti" else 0
    return road


def _sim(duration=None, rate=None):
    sim = ffi.new("ds_sim_options *")
    lib.ds_sim_options_default(sim)
    if duration is not None:
        sim.duration = float(duration)
    if rate is not None:
        sim.rate = float(rate)
    return sim


def modes(**car):
    """`dampspec modes --json` as a dict: poles, natural frequencies, damping ratios, energy shares."""
    c = _Car(**car)
    out = ffi.new("ds_modes *")
    _check(lib.ds_modes_compute(c.model, c.dampers, c.model.n_mounts, out, c.err), c.err)
    return _to_dict(lib.ds_json_modes_doc(c.model, c.dampers, out))


def frf(fmin=0.1, fmax=20.0, points=400, freq=None, phase="in", **car):
    """`dampspec frf --json` as a dict: the analytic response of the (linearised) car per metre of road."""
    c = _Car(**car)
    if freq is not None:
        f = ffi.new("double[]", [float(x) for x in freq])
        n = len(freq)
    else:
        n = int(points)
        f = ffi.new("double[]", n)
        _check(lib.ds_frf_log_grid(float(fmin), float(fmax), n, f, c.err), c.err)
    pts = ffi.new("ds_frf_point[]", n)
    linearised = ffi.new("int *")
    anti = 1 if phase == "anti" else 0
    _check(lib.ds_frf_compute(c.model, c.dampers, c.model.n_mounts, anti, f, n, pts, linearised, c.err), c.err)
    return _to_dict(lib.ds_json_frf_doc(c.model, c.dampers, pts, n, linearised[0], anti))


def simulate(step=None, ramp=0.0, sweep=None, sweep_law="log", amplitude=None, velocity=None, phase="in",
             duration=None, rate=None, **car):
    """`dampspec simulate --json` as a dict (step metrics for a step, a channel summary otherwise), plus
    "channels": {name: numpy array} and "units": {name: unit} of the whole run."""
    c = _Car(**car)
    road = _road(c.err, step, ramp, sweep, sweep_law, amplitude, velocity, phase)
    sim = _sim(duration, rate)
    run = ffi.new("ds_channels **")
    _check(lib.ds_simulate(c.model, c.dampers, c.model.n_mounts, road, sim, run, c.err), c.err)
    ch = run[0]
    try:
        metrics = ffi.NULL
        if step is not None:
            metrics = ffi.new("ds_step_metrics *")
            _check(lib.ds_step_metrics_compute(c.model, ch, road.amplitude, metrics, c.err), c.err)
        result = _to_dict(lib.ds_json_simulate_doc(c.model, c.dampers, road, sim, ch, metrics))
        result["channels"], result["units"] = _channels(ch)
    finally:
        lib.ds_channels_free(ch)
    return result


def sweep(sweep, amplitude=None, velocity=None, sweep_law="log", phase="in", duration=None, rate=None,
          estimator="sweep", nfft=None, overlap=None, bands=None, max_crossings=100000, **car):
    """`dampspec sweep --json` as a dict: the transfer-function estimate of every output channel against
    the road, band RMS (time and spectral), peaks, damper regions and knee crossings per band, plus the
    run's "channels" and "units". duration None: the sweep plus 30 time constants of its slowest mode."""
    c = _Car(**car)
    road = _road(c.err, None, 0.0, sweep, sweep_law, amplitude, velocity, phase)
    sim = _sim(duration, rate)
    if duration is None:
        sim.duration = lib.ds_metrics_sweep_duration(c.model, c.dampers, c.model.n_mounts, road)
    opt = ffi.new("ds_sweep_options *")
    lib.ds_sweep_options_default(opt)
    method = ffi.new("ds_spectral_method *")
    _check(lib.ds_spectral_method_parse(estimator.encode(), method, c.err), c.err)
    lib.ds_glue_set_spectral(ffi.addressof(opt.spectral), method[0], int(nfft or 0),
                             -1.0 if overlap is None else float(overlap))
    if bands is not None:
        text = bands if isinstance(bands, str) else ",".join("%s:%s" % (_number(a), _number(b)) for a, b in bands)
        _check(lib.ds_bandrms_parse(text.encode(), ffi.addressof(opt.bands), c.err), c.err)
    opt.max_crossings = int(max_crossings)
    res = ffi.new("ds_sweep_result **")
    _check(lib.ds_sweep_run(c.model, c.dampers, c.model.n_mounts, road, sim, opt, res, c.err), c.err)
    r = res[0]
    try:
        tree = lib.ds_json_sweep(c.model, c.dampers, lib.ds_json_input(c.model, road, sim, r.run.n), r)
        result = _to_dict(tree)
        result["channels"], result["units"] = _channels(r.run)
    finally:
        lib.ds_sweep_result_free(r)
    return result


def doe(factors, response=None, center=False, threads=0, step=None, ramp=0.0, sweep=None, sweep_law="log",
        amplitude=None, velocity=None, phase="in", duration=None, rate=None, **car):
    """`dampspec doe --json` as a dict: the two-level full factorial of factors ("NAME=LOW:HIGH", e.g.
    "hs=500:2000") on a step or sweep load case, responses as the CLI's --response texts (default: the
    load case's default metrics), effects in Pareto order. A sweep without duration records each run for
    its own ring-out, as the command does."""
    c = _Car(**car)
    road = _road(c.err, step, ramp, sweep, sweep_law, amplitude, velocity, phase)
    sim = _sim(duration, rate)
    if sweep is not None and duration is None:
        sim.duration = 0.0  # DS_METRICS_DURATION_AUTO
    factors = [factors] if isinstance(factors, str) else list(factors)
    f = ffi.new("ds_doe_factor[]", max(1, len(factors)))
    for i, text in enumerate(factors):
        _check(lib.ds_doe_factor_parse(text.encode(), c.model.kind, ffi.addressof(f[i]), c.err), c.err)
    _check(lib.ds_doe_factors_check(f, len(factors), c.err), c.err)
    if response is None:
        resp = ffi.new("ds_metric[]", lib.DS_METRICS_MAX)
        n_resp = min(lib.ds_metrics_default(c.model, road, resp, lib.DS_METRICS_MAX), lib.DS_METRICS_MAX)
    else:
        texts = [response] if isinstance(response, str) else list(response)
        resp = ffi.new("ds_metric[]", max(1, len(texts)))
        for i, text in enumerate(texts):
            _check(lib.ds_metric_grammar_parse_run(text.encode(), c.model, road, ffi.addressof(resp[i]), c.err), c.err)
        n_resp = len(texts)
    opt = ffi.new("ds_doe_options *")
    lib.ds_doe_options_default(opt)
    opt.center = 1 if center else 0
    opt.threads = int(threads)
    res = ffi.new("ds_doe_result **")
    _check(lib.ds_doe_simulate_mounts(f, len(factors), c.vehicle, c.dampers, c.model.n_mounts, road, sim, resp, n_resp,
                                      opt, res, c.err), c.err)
    try:
        spec = ffi.new("char[]", 256)
        lib.ds_damper_spec_format(c.dampers, spec, 256)
        return _to_dict(lib.ds_json_doe(c.model.kind, spec, lib.ds_json_input(ffi.NULL, road, sim, 0), res[0]))
    finally:
        lib.ds_doe_result_free(res[0])


def design(free, target=(), minimize=None, maximize=None, pareto=None, points=None, seed=None, budget=None,
           threads=0, spec_velocities=None, step=None, ramp=0.0, sweep=None, sweep_law="log", amplitude=None,
           velocity=None, phase="in", duration=None, rate=None, **car):
    """`dampspec design --json` as a dict: the damper (free "NAME=LO:HI" variables of the base car and
    damper) that meets the targets ("METRIC OP VALUE [+- X%]") on one step or sweep load case, with the
    objective minimize=/maximize=METRIC or pareto=(M1, M2), its specification and tolerance band. The
    base damper is the car's (damper=, cs=, rebound=/compression=), as --base. When the targets cannot
    all be met the dict holds the closest design and its "infeasible" block (the command exits 3)."""
    c = _Car(**car)
    road = _road(c.err, step, ramp, sweep, sweep_law, amplitude, velocity, phase)
    p = ffi.new("ds_design_problem *")
    lib.ds_design_problem_init(p)
    p.vehicle = c.vehicle[0]
    p.base = c.dampers[0]
    free = [free] if isinstance(free, str) else list(free)
    if not 1 <= len(free) <= lib.DS_DESIGN_MAX_FREE:
        raise Error(1, "free", "give 1 to %d free variables NAME=LO:HI" % lib.DS_DESIGN_MAX_FREE)
    for k, text in enumerate(free):
        _check(lib.ds_design_free_parse(text.encode(), c.model.kind, ffi.addressof(p.free[k]), c.err), c.err)
    p.n_free = len(free)
    _check(lib.ds_doe_factors_check(p.free, p.n_free, c.err), c.err)
    load = p.loads[0]
    load.name = (b"step", b"sweep", b"profile")[lib.ds_glue_road_kind(road)]
    load.road = road[0]
    load.sim = _sim(duration, rate)[0]
    if sweep is not None and duration is None:
        load.sim.duration = 0.0  # DS_METRICS_DURATION_AUTO: each run records its own ring-out
    p.n_loads = 1
    names = ffi.new("const char *[]", [ffi.cast("const char *", load.name)])
    ctx = ffi.new("ds_metric_context *", {"model": c.model, "base": ffi.addressof(p.base), "load_names": names,
                                           "roads": ffi.addressof(load.road), "n_loads": 1, "allow_modal": 1,
                                           "suggest": 1})
    targets = [target] if isinstance(target, str) else list(target)
    if len(targets) > lib.DS_DESIGN_MAX_TARGETS:
        raise Error(1, "target", "at most %d targets" % lib.DS_DESIGN_MAX_TARGETS)
    for i, text in enumerate(targets):
        _check(lib.ds_design_target_parse(b"--target", text.encode(), ctx, ffi.addressof(p.targets[i]), c.err), c.err)
    p.n_targets = len(targets)
    goals = [(w, m) for w, m in (("minimize", minimize), ("maximize", maximize), ("pareto", pareto)) if m is not None]
    if len(goals) > 1:
        raise Error(1, "objective", "give one objective: minimize=, maximize= or pareto=")
    if goals:
        word, metrics = goals[0]
        metrics = (metrics.split(",") if isinstance(metrics, str) else list(metrics)) if word == "pareto" else [metrics]
        if len(metrics) != (2 if word == "pareto" else 1):
            raise Error(1, "pareto", "pareto needs two metrics (M1, M2)")
        p.goal = lib.ds_glue_design_goal(word.encode())
        for j, text in enumerate(metrics):
            _check(lib.ds_metric_grammar_parse(text.encode(), ctx, ffi.addressof(p.objective[j]), c.err), c.err)
    if spec_velocities is not None:
        v = [float(x) for x in spec_velocities]
        if not 1 <= len(v) <= lib.DS_DESIGN_MAX_SPEC:
            raise Error(1, "spec_velocities", "give 1 to %d velocities" % lib.DS_DESIGN_MAX_SPEC)
        for k, x in enumerate(v):
            p.spec_velocities[k] = x
        p.n_spec = len(v)
    if points is not None:
        p.pareto_points = int(points)
    if seed is not None:
        p.seed = int(seed)
    if budget is not None:
        p.budget = int(budget)
    p.threads = int(threads)
    _check(lib.ds_design_check(p, c.err), c.err)
    res = ffi.new("ds_design_result **")
    _check(lib.ds_design_run(p, res, c.err), c.err)
    try:
        return _to_dict(lib.ds_design_json(p, res[0]))
    finally:
        lib.free(res[0])


lib.ds_init(ffi.NULL)
