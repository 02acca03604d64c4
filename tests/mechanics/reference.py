#!/usr/bin/env python3
"""reference.py - independent reference solutions of the eight mechanics examples.

Each system of the examples specification (rotational mechanics examples: CoupledClutches,
First, Friction, LossyGearDemo1/2, SimpleGearShift, OneWayClutch, Backlash) is written here by
hand as its own small set of equations: a state vector, the modes of its friction elements and
the torque each stuck element needs to stay stuck. Nothing here calls ptsim or shares its code;
this is the independent route the examples are checked against (tests/mechanics/tube.py).

Method
  * First is linear: x' = A x with the sine drive as two more states (s' = w c, c' = -w s), so
    x(t + dt) = expm(A dt) x(t) exactly; expm by scaling and squaring of a Taylor series.
  * The springDamper pendulum of Backlash is a damped oscillator with a closed form.
  * Everything else: classical RK4 with a fixed step H_DEFAULT (1e-4 s), restarted at every event.
    Every discontinuity is an event: a mode change of a friction element, a branch change of the
    lossy-gear law, a region change of the backlash law, a signal step or kink (time events,
    reached exactly). Between events every right-hand side is smooth, so RK4 keeps its order.
    State events are located by bisection of one RK4 step from the last accepted point, to
    BISECT_TOL_S (1e-12 s). At an event the CSV gets two rows with the same time: the left
    limit (old modes), then the right limit (new modes).
  * The step: the fastest dynamics are about 80 rad/s (First, Backlash: sqrt(c/J)); the RK4
    error per unit time scales as (w h)^4 ~ (80 * 1e-4)^4 = 4e-9, relative, against a tube of
    2e-3 relative. `reference.py check` halves the step and reports the largest change of every
    signal as a fraction of its tube value half-width (it must stay << 1; it is below 1e-7 for
    every system); `all --check` (the CTest fixture) compares with twice the step.

Friction logic (the specification's Coulomb-friction rules): modes -1 backward, 0 stuck,
+1 forward, 2 free. A free element engages when its normal force becomes positive: sliding in
the direction of its relative speed, or stuck at zero speed. A sliding element whose relative
speed reaches zero sticks, and the stuck test is made at once: when the torque it needs leaves
[-tau0_max, tau0_max] it starts sliding in the direction of that torque with the sliding torque
at zero speed. The rows at a break-away show mode 0 and the start flag 1.

Usage:
  reference.py all --out DIR            every system, DIR/<file>.csv (file = example file stem)
  reference.py coupled_clutches --out DIR [--step H]
  reference.py check [SYSTEM ...]       step-halving check (prints the figures, exit 1 if bad)
  reference.py list
"""
import argparse
import math
import os
import sys

FREE = 2
STUCK = 0
H_DEFAULT = 1e-4
BISECT_TOL_S = 1e-12
SIG_EPS_S = 1e-12   # signals are read this far inside the current interval between time events
INF = float("inf")


# ---- signals (the examples specification: all plus offset, start default 0) -------------------

def sig_sine(t, amplitude, freq_hz, phase_rad=0.0, start_s=0.0, offset=0.0):
    return offset + (amplitude * math.sin(2.0 * math.pi * freq_hz * (t - start_s) + phase_rad) if t >= start_s else 0.0)


def sig_step(t, height, start_s, offset=0.0):
    return offset + (height if t >= start_s else 0.0)


def sig_ramp(t, height, duration_s, start_s, offset=0.0):
    return offset + height * min(max((t - start_s) / duration_s, 0.0), 1.0)


def sig_pulse(t, amplitude, width_pct, period_s, start_s, offset=0.0):
    if t < start_s:
        return offset
    phase = math.fmod(t - start_s, period_s)
    return offset + (amplitude if phase < width_pct / 100.0 * period_s else 0.0)


def sgn(v):
    return 1 if v > 0 else (-1 if v < 0 else 0)


# ---- the integrator with events -----------------------------------------------------------------

class System:
    """One example. Subclasses give: name, stem, t_end, dt_out, columns, time_events, x0(),
    m0(), rhs(t, x, m), gfun(t, x, m) (event functions, > 0 while the modes hold), resolve(t, x,
    m) -> (x, m, flags) at an event, out(t, x, m, flags, show_flags)."""
    time_events = ()
    mode_suffixes = (".mode", ".startForward", ".startBackward", ".stuck")

    def __init__(self):
        self.t_lo = -INF
        self.t_hi = INF

    def ts(self, t):
        """the time at which signals are read: inside the interval between time events, so that a
        step at t_e is seen before it up to t_e and after it from t_e on"""
        return min(max(t, self.t_lo), self.t_hi)


def rk4(sys_, t, x, h, m):
    k1 = sys_.rhs(t, x, m)
    k2 = sys_.rhs(t + 0.5 * h, [xi + 0.5 * h * ki for xi, ki in zip(x, k1)], m)
    k3 = sys_.rhs(t + 0.5 * h, [xi + 0.5 * h * ki for xi, ki in zip(x, k2)], m)
    k4 = sys_.rhs(t + h, [xi + h * ki for xi, ki in zip(x, k3)], m)
    return [xi + h / 6.0 * (a + 2.0 * b + 2.0 * c + d) for xi, a, b, c, d in zip(x, k1, k2, k3, k4)]


def crossed(g0, g1):
    return any(a > 0.0 and b <= 0.0 for a, b in zip(g0, g1))


class RefError(Exception):
    pass


def simulate(sys_, h=H_DEFAULT):
    """rows: list of (time, values, side) with side 0 grid, -1 left limit, +1 right limit;
    events: list of event times"""
    rows = []
    events = []
    tev = sorted(sys_.time_events)
    n_out = int(round(sys_.t_end / sys_.dt_out))
    sys_.t_lo, sys_.t_hi = -INF, (tev[0] - SIG_EPS_S if tev else INF)

    t = 0.0
    x = list(sys_.x0())
    m = dict(sys_.m0())
    x, m, flags = sys_.resolve(0.0, x, m)
    if flags:
        rows.append((0.0, sys_.out(0.0, x, m, flags, False), -1))
        rows.append((0.0, sys_.out(0.0, x, m, flags, True), 1))
        events.append(0.0)
    else:
        rows.append((0.0, sys_.out(0.0, x, m, {}, True), 0))

    def event_rows(te, x, m):
        left = sys_.out(te, x, m, {}, True)
        x, m2, fl = sys_.resolve(te, x, m)
        rows.append((te, left, -1))
        rows.append((te, sys_.out(te, x, m2, fl, True), 1))
        events.append(te)
        return x, m2

    ie = 0
    k = 1
    while k <= n_out:
        t_grid = k * sys_.dt_out
        t_e = tev[ie] if ie < len(tev) else INF
        is_time_event = t_e <= t_grid + 1e-9
        target = t_e if is_time_event else t_grid
        while t < target - 1e-14:
            hh = min(h, target - t)
            if target - (t + hh) < 1e-14:
                hh = target - t
            g0 = sys_.gfun(sys_.ts(t), x, m)
            x1 = rk4(sys_, t, x, hh, m)
            g1 = sys_.gfun(sys_.ts(t + hh), x1, m)
            if crossed(g0, g1):
                lo, hi, xhi = 0.0, hh, x1
                while hi - lo > BISECT_TOL_S:
                    mid = 0.5 * (lo + hi)
                    xm = rk4(sys_, t, x, mid, m)
                    if crossed(g0, sys_.gfun(sys_.ts(t + mid), xm, m)):
                        hi, xhi = mid, xm
                    else:
                        lo = mid
                t = t + hi
                x, m = event_rows(t, xhi, m)
                continue
            # a function at or below zero must be moving back up (a just-started element, a
            # region just entered); one going further down means an inconsistent mode
            for i, (a, b) in enumerate(zip(g0, g1)):
                if a <= 0.0 and b < a - 1e-9 * (1.0 + abs(a)):
                    raise RefError("%s: t=%.12g: event function %d goes the wrong way (%g -> %g), modes %r"
                                   % (sys_.name, t, i, a, b, m))
            t += hh
            x = x1
        t = target
        if is_time_event:
            sys_.t_lo = t_e + SIG_EPS_S
            ie += 1
            sys_.t_hi = tev[ie] - SIG_EPS_S if ie < len(tev) else INF
            x, m = event_rows(t, x, m)
            if abs(t_e - t_grid) <= 1e-9:
                k += 1
        else:
            rows.append((t_grid, sys_.out(t_grid, x, m, {}, True), 0))
            k += 1
    return rows, events


# ---- generic Coulomb-friction mode resolution -------------------------------------------------

def resolve_friction(sys_, t, x, m, names):
    """The specification's rules at an event, for the friction elements `names` of sys_, which
    provides v(e, x) (relative speed), engaged(e, t) (normal force > 0), limit(e, t) (tau0_max),
    one_way (set of names that hold any negative torque) and needed(t, x, m) (the torque each
    stuck element needs, positive = would slide forward). Returns (m, flags)."""
    t1 = t + SIG_EPS_S          # the right limit of the inputs
    m = dict(m)
    flags = {}
    started = set()
    for _ in range(100):
        changed = False
        for e in names:
            eng = sys_.engaged(e, t1)
            if m[e] == FREE and eng:
                v = sys_.v(e, x)
                m[e] = STUCK if abs(v) <= 1e-12 else sgn(v)
                changed = True
            elif m[e] != FREE and not eng:
                m[e] = FREE
                started.discard(e)
                flags.pop(e, None)
                changed = True
        for e in names:
            if m[e] in (1, -1) and e not in started and m[e] * sys_.v(e, x) <= 0.0:
                m[e] = STUCK
                changed = True
        if changed:
            continue
        stuck = [e for e in names if m[e] == STUCK]
        if not stuck:
            break
        need = sys_.needed(t1, x, m)
        worst, worst_excess, worst_dir = None, 0.0, 0
        for e in stuck:
            lim = sys_.limit(e, t1)
            if need[e] - lim > worst_excess:
                worst, worst_excess, worst_dir = e, need[e] - lim, 1
            if e not in sys_.one_way and -lim - need[e] > worst_excess:
                worst, worst_excess, worst_dir = e, -lim - need[e], -1
        if worst is None:
            break
        m[worst] = worst_dir
        started.add(worst)
        flags[worst] = worst_dir
    else:
        raise RefError("%s: t=%.12g: friction modes do not settle" % (sys_.name, t))
    return m, flags


def friction_gfun(sys_, t, x, m, names, need):
    """event functions of friction elements: sliding -> speed through zero; stuck -> needed torque
    out of the band; engaged <-> free through the normal force"""
    g = []
    for e in names:
        if m[e] in (1, -1):
            g.append(m[e] * sys_.v(e, x))
        elif m[e] == STUCK:
            lim = sys_.limit(e, t)
            g.append(lim - need[e])
            if e not in sys_.one_way:
                g.append(lim + need[e])
        if e not in sys_.one_way:
            fn = sys_.fn(e, t)
            g.append(fn if m[e] != FREE else -fn)
    return g


def friction_out(m, flags, show_flags, e):
    """mode, startBackward, startForward of element e (mode 0 at a break-away row)"""
    mode = STUCK if e in flags else m[e]
    f = flags.get(e, 0) if show_flags else 0
    return [mode, 1 if f < 0 else 0, 1 if f > 0 else 0]


def chain(J, F, link_stuck, link_tau, ground_stuck):
    """Bodies 0..n-1 in a row (inertias J, external torques F), link k between body k and k+1 acting
    +tau on body k and -tau on body k+1: stuck (rigid) or a known torque link_tau[k]; a body with
    ground_stuck is held by a stuck ground friction (body gets -G). Returns the accelerations, the
    needed torque of every stuck link and of every stuck ground element."""
    n = len(J)
    a = [0.0] * n
    need_link = {}
    need_ground = {}
    s = 0
    while s < n:
        e = s
        while e < n - 1 and link_stuck[e]:
            e += 1
        tl = link_tau[s - 1] if s > 0 else 0.0
        tr = link_tau[e] if e < n - 1 else 0.0
        grounds = [k for k in range(s, e + 1) if ground_stuck[k]]
        if not grounds:
            acc = (sum(F[s:e + 1]) - tl + tr) / sum(J[s:e + 1])
            cum_j = cum_f = 0.0
            for k in range(s, e + 1):
                a[k] = acc
            for k in range(s, e):
                cum_j += J[k]
                cum_f += F[k]
                need_link[k] = cum_j * acc - cum_f + tl
        else:
            if len(grounds) > 1:
                raise RefError("two stuck ground elements in one rigid group")
            gk = grounds[0]
            cum_f = 0.0
            for k in range(s, gk):
                cum_f += F[k]
                need_link[k] = -cum_f + tl
            cum_f = 0.0
            for k in range(e - 1, gk - 1, -1):
                cum_f += F[k + 1]
                need_link[k] = cum_f + tr
            need_ground[gk] = sum(F[s:e + 1]) - tl + tr
        s = e + 1
    return a, need_link, need_ground


class FrictionSystem(System):
    """a system whose discrete state is the modes of its friction elements `elems` (the generic
    rules above); subclasses give v, fn, engaged, limit and needed"""
    elems = ()
    one_way = frozenset()

    def gfun(self, t, x, m):
        return friction_gfun(self, t, x, m, self.elems, self.needed(t, x, m))

    def resolve(self, t, x, m):
        m, flags = resolve_friction(self, t, x, m, self.elems)
        return x, m, flags


class ChainSystem(FrictionSystem):
    """bodies in a row (chain()): x = [angles..., speeds...]; subclasses give _chain(t, x, m)"""

    def rhs(self, t, x, m):
        a, _, _ = self._chain(self.ts(t), x, m)
        n = len(x) // 2
        return x[n:] + a


# ---- CoupledClutches ------------------------------------------------------------------------------

class CoupledClutches(ChainSystem):
    name, stem = "CoupledClutches", "coupled_clutches"
    t_end, dt_out = 1.5, 0.0005
    time_events = (0.4, 0.9)
    elems = ("clutch1", "clutch2", "clutch3")
    columns = (["J1.phi", "J1.w"]
               + [c + q for c in ("clutch1", "clutch2", "clutch3") for q in (".phi_rel", ".w_rel")]
               + [c + q for c in ("clutch1", "clutch2", "clutch3") for q in (".mode", ".startBackward", ".startForward")])
    J = (1.0, 1.0, 1.0, 1.0)
    fn_max_n, mu, peak, cgeo_m = 20.0, 0.5, 1.1, 1.0

    def u(self, e, t):
        if e == "clutch1":
            return sig_sine(t, 1.0, 0.2, math.pi / 2.0)
        return sig_step(t, 1.0, 0.4 if e == "clutch2" else 0.9)

    def fn(self, e, t):
        return self.fn_max_n * self.u(e, t)

    def engaged(self, e, t):
        return self.fn(e, t) > 0.0

    def limit(self, e, t):
        return self.peak * self.cgeo_m * self.fn(e, t) * self.mu

    def v(self, e, x):
        k = self.elems.index(e)
        return x[5 + k] - x[4 + k]

    def x0(self):
        return [0.0, 0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0]

    def m0(self):
        return {c: FREE for c in self.elems}

    def _chain(self, t, x, m):
        F = [sig_sine(t, 10.0, 5.0), 0.0, 0.0, 0.0]
        stuck = [m[c] == STUCK for c in self.elems]
        tau = [m[c] * self.cgeo_m * self.fn(c, t) * self.mu if m[c] in (1, -1) else 0.0 for c in self.elems]
        return chain(self.J, F, stuck, tau, [False] * 4)

    def needed(self, t, x, m):
        _, nl, _ = self._chain(t, x, m)
        return {c: nl.get(k, 0.0) for k, c in enumerate(self.elems)}

    def out(self, t, x, m, flags, show_flags):
        r = [x[0], x[4]]
        for k in range(3):
            r += [x[k + 1] - x[k], x[5 + k] - x[4 + k]]
        for c in self.elems:
            r += friction_out(m, flags, show_flags, c)
        return r


# ---- First (linear: matrix exponential) ---------------------------------------------------------

def mat_mul(a, b):
    n, p, q = len(a), len(b), len(b[0])
    return [[sum(a[i][k] * b[k][j] for k in range(p)) for j in range(q)] for i in range(n)]


def expm(a):
    """exp(a) by scaling and squaring with a Taylor series to order 20 (norm <= 0.5 after scaling:
    truncation error < 0.5^21 / 21! ~ 1e-26 relative)"""
    n = len(a)
    norm = max(sum(abs(v) for v in row) for row in a)
    s = max(0, int(math.ceil(math.log2(norm / 0.5)))) if norm > 0.5 else 0
    sc = [[v / 2.0 ** s for v in row] for row in a]
    result = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    term = [row[:] for row in result]
    for k in range(1, 21):
        term = [[v / k for v in row] for row in mat_mul(term, sc)]
        result = [[result[i][j] + term[i][j] for j in range(n)] for i in range(n)]
    for _ in range(s):
        result = mat_mul(result, result)
    return result


class First(System):
    """inertia2 carries the motor reflected through the gear: J = 2 + 0.1 * 10^2 = 12, drive 10 x
    the motor torque; damper d = 10 from inertia2 to ground; spring c = 1e4 to inertia3 (J = 2).
    x = [phi2, w2, phi3, w3, sin(wt), cos(wt)], w = 2 pi 5."""
    name, stem = "First", "first"
    t_end, dt_out = 1.0, 0.0005
    columns = ["damper.phi_rel", "damper.w_rel", "inertia3.phi", "inertia3.w"]
    j2_kgm2 = 2.0 + 0.1 * 10.0 ** 2
    j3_kgm2 = 2.0
    c_nm_per_rad = 1e4
    d_nms_per_rad = 10.0
    w_drive_radps = 2.0 * math.pi * 5.0
    drive_gain = 10.0 * 10.0   # amplitude 10 N m times the ratio 10

    def matrix(self):
        j2, j3, c, d, w = self.j2_kgm2, self.j3_kgm2, self.c_nm_per_rad, self.d_nms_per_rad, self.w_drive_radps
        return [[0, 1, 0, 0, 0, 0],
                [-c / j2, -d / j2, c / j2, 0, self.drive_gain / j2, 0],
                [0, 0, 0, 1, 0, 0],
                [c / j3, 0, -c / j3, 0, 0, 0],
                [0, 0, 0, 0, 0, w],
                [0, 0, 0, 0, -w, 0]]

    def x0(self):
        return [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]

    def m0(self):
        return {}

    def rhs(self, t, x, m):
        return [sum(a * b for a, b in zip(row, x)) for row in self.matrix()]

    def gfun(self, t, x, m):
        return []

    def resolve(self, t, x, m):
        return x, m, {}

    def out(self, t, x, m, flags, show_flags):
        return [-x[0], -x[1], x[2], x[3]]

    def solve_exact(self):
        e = expm([[v * self.dt_out for v in row] for row in self.matrix()])
        x = self.x0()
        rows = [(0.0, self.out(0.0, x, {}, {}, True), 0)]
        n = int(round(self.t_end / self.dt_out))
        for k in range(1, n + 1):
            x = [sum(a * b for a, b in zip(row, x)) for row in e]
            rows.append((k * self.dt_out, self.out(0.0, x, {}, {}, True), 0))
        return rows, []


# ---- Friction -------------------------------------------------------------------------------------

class Friction(ChainSystem):
    """chain inertia3 (J 1) -clutch- inertia2 (J 0.05) -spring-damper- inertia1 (J 1), brake on
    inertia1 against ground. x = [phi3, phi2, phi1, w3, w2, w1]"""
    name, stem = "Friction", "friction"
    t_end, dt_out = 3.0, 0.0005
    time_events = (0.5,)
    elems = ("clutch", "brake")
    columns = ["clutch.phi_rel", "clutch.w_rel", "inertia3.phi", "inertia3.w", "spring.phi_rel", "spring.w_rel",
               "brake.mode", "brake.startBackward", "brake.startForward",
               "clutch.mode", "clutch.startBackward", "clutch.startForward"]
    J = (1.0, 0.05, 1.0)
    c_nm_per_rad, d_nms_per_rad = 160.0, 1.0

    def fn(self, e, t):
        return 160.0 if e == "clutch" else 1600.0 * sig_step(t, 1.0, 0.5)

    def engaged(self, e, t):
        return self.fn(e, t) > 0.0

    def limit(self, e, t):
        return 1.0 * 1.0 * self.fn(e, t) * 0.5

    def v(self, e, x):
        return x[4] - x[3] if e == "clutch" else x[5]

    def x0(self):
        return [0.0, 0.0, 0.0, 100.0, 90.0, 90.0]

    def m0(self):
        return {"clutch": FREE, "brake": FREE}

    def _chain(self, t, x, m):
        drive = sig_sine(t, 200.0, 100.0 / (2.0 * math.pi)) * sig_step(t, -1.0, 0.5, 1.0)
        tau_s = self.c_nm_per_rad * (x[2] - x[1]) + self.d_nms_per_rad * (x[5] - x[4])
        tau_c = m["clutch"] * 0.5 * self.fn("clutch", t) if m["clutch"] in (1, -1) else 0.0
        g_b = m["brake"] * 0.5 * self.fn("brake", t) if m["brake"] in (1, -1) else 0.0
        F = [drive, 0.0, -g_b]
        return chain(self.J, F, [m["clutch"] == STUCK, False], [tau_c, tau_s], [False, False, m["brake"] == STUCK])

    def needed(self, t, x, m):
        _, nl, ng = self._chain(t, x, m)
        return {"clutch": nl.get(0, 0.0), "brake": ng.get(2, 0.0)}

    def out(self, t, x, m, flags, show_flags):
        return ([x[1] - x[0], x[4] - x[3], x[0], x[3], x[2] - x[1], x[5] - x[4]]
                + friction_out(m, flags, show_flags, "brake") + friction_out(m, flags, show_flags, "clutch"))


# ---- LossyGearDemo1 / 2 ------------------------------------------------------------------------

class LossyGearDemo1(System):
    """Inertia1 (J 1) -lossy gear i = 2, eta1 = eta2 = 0.5- Inertia2 (J 1.5); one degree of
    freedom: x = [phi2, w2], phi1 = i phi2. Modes: gear -1/0/+1 and the branch (1, 2) of the loss
    law while rolling."""
    name, stem = "LossyGearDemo1", "lossy_gear_demo1"
    t_end, dt_out = 0.5, 0.0005
    columns = ["Inertia2.phi", "Inertia2.w", "gear.mode"]
    ratio, eta1, eta2, tau_bf1, tau_bf2 = 2.0, 0.5, 0.5, 0.0, 0.0
    J1, J2 = 1.0, 1.5
    bearing = False

    def tbf_a(self):
        if self.eta1 == 1.0 and self.eta2 == 1.0:
            return self.tau_bf1 / 2.0
        return (self.tau_bf1 - self.tau_bf2) / (self.eta1 - 1.0 / self.eta2)

    def law(self, d, br):
        """(k, c): tau_a - tau_loss = k tau_a - c for direction d and branch br"""
        if d > 0:
            return (self.eta1, self.tau_bf1) if br == 1 else (1.0 / self.eta2, self.tau_bf2)
        return (1.0 / self.eta2, -self.tau_bf2) if br == 1 else (self.eta1, -self.tau_bf1)

    def bearing_tau(self, w1):
        return 0.5 + 0.5 * abs(w1)

    def roll(self, t, w2, d, br=None):
        """acceleration of Inertia2 rolling in direction d (bearing friction at its sliding value);
        with br None the consistent branch. Returns (a2, br, branch condition)"""
        i = self.ratio
        t1 = sig_sine(t, 10.0, 1.0)
        if self.bearing:
            t1 -= d * self.bearing_tau(i * w2)
        t2 = sig_ramp(t, 5.0, 2.0, 0.0, -10.0)
        for b in ((br,) if br else (1, 2)):
            k, c = self.law(d, b)
            a2 = (t2 + i * k * t1 - i * c) / (self.J2 + i * i * k * self.J1)
            tau_a = t1 - self.J1 * i * a2
            cond = tau_a - d * self.tbf_a()
            if br or (b == 1 and cond >= 0.0) or (b == 2 and cond < 0.0):
                return a2, b, cond
        raise RefError("%s: t=%.12g: no consistent loss branch" % (self.name, t))

    def x0(self):
        return [0.0, 0.0]

    def m0(self):
        return {"gear": STUCK, "br": 0}

    def rhs(self, t, x, m):
        if m["gear"] == STUCK:
            return [x[1], 0.0]
        a2, _, _ = self.roll(self.ts(t), x[1], m["gear"], m["br"])
        return [x[1], a2]

    def gfun(self, t, x, m):
        if m["gear"] == STUCK:
            # stuck while neither direction's laws would accelerate it away from rest
            return [-self.roll(t, 0.0, 1)[0], self.roll(t, 0.0, -1)[0]]
        _, _, cond = self.roll(t, x[1], m["gear"], m["br"])
        return [m["gear"] * x[1], cond if m["br"] == 1 else -cond]

    def resolve(self, t, x, m):
        m = dict(m)
        flags = {}
        t1 = t + SIG_EPS_S
        if m["gear"] != STUCK and m["gear"] * x[1] <= 0.0:
            m["gear"] = STUCK
        if m["gear"] == STUCK:
            x = [x[0], 0.0]
            if self.roll(t1, 0.0, 1)[0] > 0.0:
                m["gear"] = 1
            elif self.roll(t1, 0.0, -1)[0] < 0.0:
                m["gear"] = -1
            if m["gear"] != STUCK:
                flags["gear"] = m["gear"]
                if self.bearing:
                    flags["bearingFriction"] = m["gear"]
        m["br"] = self.roll(t1, x[1], m["gear"])[1] if m["gear"] != STUCK else 0
        return x, m, flags

    def out(self, t, x, m, flags, show_flags):
        mode = STUCK if "gear" in flags else m["gear"]
        return [x[0], x[1], mode]


class LossyGearDemo2(LossyGearDemo1):
    """LossyGearDemo1 plus bearing friction 0.5 + 0.5 |w1| on Inertia1 (stuck limit 0.5, peak 1).
    Gear and bearing share the one degree of freedom, so they stick and start together: the
    system starts forward when, with the bearing at its forward sliding torque and the gear at its
    forward law, Inertia2 would accelerate forward (backward likewise)."""
    name, stem = "LossyGearDemo2", "lossy_gear_demo2"
    columns = ["Inertia2.phi", "Inertia2.w", "bearingFriction.mode", "bearingFriction.startBackward",
               "bearingFriction.startForward", "gear.mode"]
    bearing = True

    def out(self, t, x, m, flags, show_flags):
        mode = STUCK if "gear" in flags else m["gear"]
        f = flags.get("gear", 0) if show_flags else 0
        return [x[0], x[1], mode, 1 if f < 0 else 0, 1 if f > 0 else 0, mode]


# ---- SimpleGearShift ----------------------------------------------------------------------------

class SimpleGearShift(FrictionSystem):
    """engine (J 1) on the sun of a planetary r = 1.5, load (J 10) on the carrier, massless ring;
    clutch sun (a) - ring (b), brake ring - ground. x = [phi_sun, w_sun, phi_carrier, w_carrier];
    the ring follows from (1 + r) w_c = w_s + r w_r. tau_s: cut torque into the gear at the sun
    (the gear acts -tau_s on the engine, +(1 + r) tau_s on the load, -r tau_s on the ring)."""
    name, stem = "SimpleGearShift", "simple_gear_shift"
    t_end, dt_out = 5.0, 0.005
    time_events = (0.5, 2.0, 2.1)
    elems = ("brake", "clutch")
    columns = ["clutch.phi_rel", "clutch.w_rel", "engine.phi", "engine.w", "load.phi", "load.w",
               "brake.mode", "brake.startBackward", "brake.startForward",
               "clutch.mode", "clutch.startBackward", "clutch.startForward"]
    r = 75.0 / 50.0
    Je, Jl = 1.0, 10.0

    def u(self, t):
        return sig_ramp(t, 1.0, 0.1, 2.0)

    def fn(self, e, t):
        return 100.0 * (self.u(t) if e == "clutch" else 1.0 - self.u(t))

    def engaged(self, e, t):
        return self.fn(e, t) > 0.0

    def limit(self, e, t):
        return 1.0 * 2.0 * self.fn(e, t) * 0.5

    def w_ring(self, x):
        return ((1.0 + self.r) * x[3] - x[1]) / self.r

    def v(self, e, x):
        return self.w_ring(x) - x[1] if e == "clutch" else self.w_ring(x)

    def x0(self):
        return [0.0, 0.0, 0.0, 0.0]

    def m0(self):
        return {"brake": FREE, "clutch": FREE}

    def dyn(self, t, x, m):
        """(a_sun, a_carrier, needed torques of the stuck elements)"""
        r, je, jl = self.r, self.Je, self.Jl
        te = sig_step(t, 20.0, 0.5)
        tl = -20.0 * (x[3] / 10.471975511966) ** 2
        mb, mc = m["brake"], m["clutch"]
        tau_c = mc * 2.0 * self.fn("clutch", t) * 0.5 if mc in (1, -1) else 0.0
        tau_b = mb * 2.0 * self.fn("brake", t) * 0.5 if mb in (1, -1) else 0.0
        need = {}
        if mb == STUCK and mc == STUCK:
            ts_ = -tl / (1.0 + r)
            need["clutch"] = ts_ - te
            need["brake"] = -r * ts_ - need["clutch"]
            return 0.0, 0.0, need
        if mb == STUCK:
            ac = (tl + (1.0 + r) * (te + tau_c)) / (jl + (1.0 + r) ** 2 * je)
            a_s = (1.0 + r) * ac
            ts_ = te + tau_c - je * a_s
            need["brake"] = -r * ts_ - tau_c
            return a_s, ac, need
        if mc == STUCK:
            acc = (te + tl - tau_b) / (je + jl)
            ts_ = (jl * acc - tl) / (1.0 + r)
            need["clutch"] = -r * ts_ - tau_b
            return acc, acc, need
        ts_ = -(tau_c + tau_b) / r
        return (te - ts_ + tau_c) / je, (tl + (1.0 + r) * ts_) / jl, need

    def needed(self, t, x, m):
        return self.dyn(t, x, m)[2]

    def rhs(self, t, x, m):
        a_s, ac, _ = self.dyn(self.ts(t), x, m)
        return [x[1], a_s, x[3], ac]

    def out(self, t, x, m, flags, show_flags):
        phi_r = ((1.0 + self.r) * x[2] - x[0]) / self.r
        return ([phi_r - x[0], self.w_ring(x) - x[1], x[0], x[1], x[2], x[3]]
                + friction_out(m, flags, show_flags, "brake") + friction_out(m, flags, show_flags, "clutch"))


# ---- OneWayClutch -------------------------------------------------------------------------------

class OneWayClutch(ChainSystem):
    """inertiaIn (J 1) -one-way clutch- inertiaOut (J 1); x = [phi_in, phi_out, w_in, w_out];
    mode 0 stuck, +1 overrunning (w_rel = w_out - w_in > 0)."""
    name, stem = "OneWayClutch", "one_way_clutch"
    t_end, dt_out = 2.0, 0.0005
    time_events = (0.3, 0.95, 1.6)
    elems = ("oneWayClutch",)
    one_way = frozenset(elems)
    columns = ["inertiaIn.phi", "inertiaIn.w", "oneWayClutch.phi_rel", "oneWayClutch.w_rel"]
    mu, peak, cgeo_m, fn_max_n = 0.5, 25.0, 1.0, 3.0

    def u(self, t):
        return sig_pulse(t, 1.0, 50.0, 1.3, 0.3)

    def fn(self, e, t):
        return self.fn_max_n * self.u(t)

    def engaged(self, e, t):
        return True   # the freewheel always acts; the clutch part only adds torque

    def limit(self, e, t):
        if self.u(t) > 0.0:
            return max(self.peak, 1.0001) * self.cgeo_m * self.fn(e, t) * self.mu
        return 1e-4 * self.mu * self.cgeo_m * self.fn_max_n

    def v(self, e, x):
        return x[3] - x[2]

    def x0(self):
        return [0.0, 0.0, -0.5, 0.0]

    def m0(self):
        return {"oneWayClutch": 1}

    def _chain(self, t, x, m):
        tau = self.cgeo_m * self.fn("oneWayClutch", t) * self.mu if m["oneWayClutch"] == 1 else 0.0
        return chain((1.0, 1.0), [sig_sine(t, 10.0, 3.0), 0.0], [m["oneWayClutch"] == STUCK], [tau], [False, False])

    def needed(self, t, x, m):
        return {"oneWayClutch": self._chain(t, x, m)[1].get(0, 0.0)}

    def out(self, t, x, m, flags, show_flags):
        return [x[0], x[2], x[1] - x[0], x[3] - x[2]]


# ---- Backlash -----------------------------------------------------------------------------------

class Backlash(System):
    """two pendula J = 5 released at pi/2: springDamper (closed form: damped oscillator) and
    elastoBacklash (RK4, x = [phi, w], regions: gap, contact and released on either side, and in
    contact which of tc, td the min/max picks)."""
    name, stem = "Backlash", "backlash"
    t_end, dt_out = 1.0, 0.0005
    columns = ["springDamper.phi_rel", "springDamper.w_rel", "elastoBacklash.phi_rel", "elastoBacklash.w_rel"]
    J, c, d, b = 5.0, 2e4, 50.0, math.pi / 4.0
    phi0 = math.pi / 2.0

    def spring_damper(self, t):
        sigma = self.d / (2.0 * self.J)
        wn2 = self.c / self.J
        wd = math.sqrt(wn2 - sigma * sigma)
        e = math.exp(-sigma * t)
        phi = e * self.phi0 * (math.cos(wd * t) + sigma / wd * math.sin(wd * t))
        w = -self.phi0 * wn2 / wd * e * math.sin(wd * t)
        return phi, w

    def classify(self, x):
        phi, w = x
        hb = self.b / 2.0
        td = self.d * w
        if phi > hb:
            tc = self.c * (phi - hb)
            if tc + td <= 0.0:
                return ("r+", "")
            return ("c+", "d" if td < tc else "c")
        if phi < -hb:
            tc = self.c * (phi + hb)
            if tc + td >= 0.0:
                return ("r-", "")
            return ("c-", "d" if td > tc else "c")
        return ("gap", "")

    def x0(self):
        return [self.phi0, 0.0]

    def m0(self):
        return {"region": self.classify(self.x0())}

    def torque(self, x, m):
        reg, sub = m["region"]
        if reg in ("gap", "r+", "r-"):
            return 0.0
        hb = self.b / 2.0
        tc = self.c * (x[0] - hb) if reg == "c+" else self.c * (x[0] + hb)
        return tc + self.d * x[1] if sub == "d" else 2.0 * tc

    def rhs(self, t, x, m):
        return [x[1], -self.torque(x, m) / self.J]

    def gfun(self, t, x, m):
        phi, w = x
        hb = self.b / 2.0
        reg, sub = m["region"]
        td = self.d * w
        if reg == "gap":
            return [hb - phi, phi + hb]
        if reg in ("c+", "r+"):
            tc = self.c * (phi - hb)
            if reg == "r+":
                return [phi - hb, -(tc + td)]
            return [phi - hb, tc + td, (tc - td) if sub == "d" else (td - tc)]
        tc = self.c * (phi + hb)
        if reg == "r-":
            return [-hb - phi, tc + td]
        return [-hb - phi, -(tc + td), (td - tc) if sub == "d" else (tc - td)]

    def resolve(self, t, x, m):
        return x, {"region": self.classify(x)}, {}

    def out(self, t, x, m, flags, show_flags):
        phi, w = self.spring_damper(t)
        return [phi, w, x[0], x[1]]


SYSTEMS = [CoupledClutches, First, Friction, LossyGearDemo1, LossyGearDemo2, SimpleGearShift, OneWayClutch, Backlash]
BY_STEM = {s.stem: s for s in SYSTEMS}


def solve(cls, h=H_DEFAULT, route="default"):
    """route: default (closed form for First, RK4 otherwise) or rk4 (RK4 for First too)"""
    s = cls()
    if isinstance(s, First) and route == "default":
        return s, s.solve_exact()
    return s, simulate(s, h)


def fmt(v):
    if isinstance(v, int):
        return str(v)
    return repr(float(v))


def write_csv(path, sys_, rows):
    with open(path, "w") as f:
        f.write(",".join(["time"] + list(sys_.columns)) + "\n")
        for t, vals, _ in rows:
            f.write(",".join([fmt(t)] + [fmt(v) for v in vals]) + "\n")


def tube_half_widths(sys_, rows):
    """value half-width 2e-3 (range + |min|) of each column, time half-width 2e-3 t_end"""
    dv = []
    for j in range(len(sys_.columns)):
        col = [r[1][j] for r in rows]
        lo, hi = min(col), max(col)
        dv.append(2e-3 * ((hi - lo) + abs(lo)))
    return dv, 2e-3 * sys_.t_end


def compare_runs(s, run_a, run_b):
    """the largest difference of each signal between two runs on the output grid as a fraction of
    its tube value half-width, the largest event time difference as a fraction of the time
    half-width (inf if the event counts differ) and whether the modes agree on the grid"""
    (rows_a, ev_a), (rows_b, ev_b) = run_a, run_b
    dv, dt = tube_half_widths(s, rows_b)
    ga = {round(t / s.dt_out): v for t, v, side in rows_a if side >= 0}
    gb = {round(t / s.dt_out): v for t, v, side in rows_b if side >= 0}
    keys = ga.keys() & gb.keys()
    worst = {}
    modes_equal = True
    for j, name in enumerate(s.columns):
        if name.endswith(System.mode_suffixes):
            modes_equal = modes_equal and all(ga[k][j] == gb[k][j] for k in keys)
            continue
        worst[name] = max(abs(ga[k][j] - gb[k][j]) / dv[j] if dv[j] > 0 else 0.0 for k in keys)
    if len(ev_a) != len(ev_b):
        ev = INF
    else:
        ev = max([abs(a - b) / dt for a, b in zip(ev_a, ev_b)] + [0.0])
    return worst, ev, modes_equal


def report_check(s, what, worst, ev, n_ev, modes_equal, limit=1e-2):
    """prints one line; True when every change is below limit (a fraction of the tube)"""
    w = max(worst.values()) if worst else 0.0
    print("%-18s %s: worst signal change %.2e of the tube value half-width (%s), event times %.2e of "
          "the time half-width, %d events, modes %s" % (s.name, what, w, max(worst, key=worst.get) if worst else "-",
                                                          ev, n_ev, "equal" if modes_equal else "DIFFER"))
    return w < limit and ev < limit and modes_equal


def check_step(cls, h, h2):
    """solves with steps h and h2 (First: RK4 both, and RK4 h against the closed form)"""
    s, run_a = solve(cls, h, "rk4")
    _, run_b = solve(cls, h2, "rk4")
    worst, ev, me = compare_runs(s, run_a, run_b)
    ok = report_check(s, "h=%g vs %g" % (h, h2), worst, ev, len(run_a[1]), me)
    if isinstance(s, First):
        _, exact = solve(cls, h)
        worst, ev, me = compare_runs(s, run_a, exact)
        ok = report_check(s, "RK4 h=%g vs closed form" % h, worst, ev, 0, me) and ok
    return ok


def main(argv):
    ap = argparse.ArgumentParser(description="independent reference solutions of the mechanics examples")
    ap.add_argument("what", nargs="+", help="all | list | check | a system's file stem (coupled_clutches, ...)")
    ap.add_argument("--out", help="directory for STEM.csv")
    ap.add_argument("--step", type=float, default=H_DEFAULT, help="RK4 step in s (default %g)" % H_DEFAULT)
    ap.add_argument("--check", action="store_true",
                    help="with all/SYSTEM: also solve with twice the step; exit 1 if a signal changes by more "
                         "than 1e-2 of its tube value half-width, an event by 1e-2 of the time half-width, "
                         "or a mode on the grid")
    a = ap.parse_args(argv)
    if a.what[0] == "list":
        for s in SYSTEMS:
            print(s.stem, s.name)
        return 0
    if a.what[0] == "check":
        stems = a.what[1:] or [s.stem for s in SYSTEMS]
        ok = True
        for stem in stems:
            ok = check_step(BY_STEM[stem], a.step, a.step / 2.0) and ok
        return 0 if ok else 1
    stems = [s.stem for s in SYSTEMS] if a.what[0] == "all" else a.what
    if not a.out:
        ap.error("--out DIR is needed")
    os.makedirs(a.out, exist_ok=True)
    if a.check and 2.0 * a.step > min(s.dt_out for s in SYSTEMS):
        ap.error("--check needs twice the step within the output interval")
    ok = True
    for stem in stems:
        if stem not in BY_STEM:
            ap.error("unknown system %s (reference.py list)" % stem)
        s, run = solve(BY_STEM[stem], a.step)
        rows, events = run
        write_csv(os.path.join(a.out, stem + ".csv"), s, rows)
        print("%-18s %d rows, %d events" % (s.name, len(rows), len(events)))
        if a.check:
            _, coarse = solve(BY_STEM[stem], 2.0 * a.step, "rk4")
            worst, ev, me = compare_runs(s, coarse, run)
            ok = report_check(s, "step %g vs %g" % (2.0 * a.step, a.step), worst, ev, len(events), me) and ok
    return 0 if ok else 1


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except RefError as e:
        print("reference.py: " + str(e), file=sys.stderr)
        sys.exit(1)
