"""The compiled right-hand side and Dormand–Prince 5(4) loop (numba); see :mod:`.kernel`.

Imported only by :func:`drivetrain_cli.analysis.time.kernel.integrate`, so that numba is never
loaded unless the compiled integrator is asked for. Cached to disk by numba after the first run,
in the user's cache folder (:mod:`.jit_cache`), configured before the first decorator below.

Arrays are copied by explicit loops, never ``a[:] = b`` or ``ys[0] = y``, and the grid is
searched by bisection, not ``np.searchsorted``: numba compiles a shape-mismatch error message
(its unicode string code) for every slice assignment and a generic search with its side
string, a third of the first run's compile (benchmarks/bench_first_run.py --parts).
"""

import numba
import numpy as np

from .jit_cache import configure

configure()


@numba.njit(cache=True)
def _interp(x, grid, values):
    """Linear interpolation of values (g,) on the ascending grid (g,), held beyond its ends."""
    g = grid.size
    if g == 1 or x <= grid[0]:
        return values[0]
    if x >= grid[g - 1]:
        return values[g - 1]
    k, hi = 0, g - 1  # bisection to grid[k] < x <= grid[k + 1] (np.searchsorted's, less
    while hi - k > 1:  # to compile: its generic compare and side-string code)
        mid = (k + hi) // 2
        if grid[mid] < x:
            k = mid
        else:
            hi = mid
    u = (x - grid[k]) / (grid[k + 1] - grid[k])
    return values[k] + u * (values[k + 1] - values[k])


@numba.njit(cache=True)
def _step(t, times):
    """The tip-in/tip-out factor s(t) of :func:`..integrate.step_factor`."""
    t_on, rise, t_off, fall = times[0], times[1], times[2], times[3]
    if t < t_on:
        return 0.0
    up = 1.0 if rise <= 0.0 else min((t - t_on) / rise, 1.0)
    if t < t_off:
        return up
    down = 1.0 if fall <= 0.0 else min((t - t_off) / fall, 1.0)
    return up * (1.0 - down)


@numba.njit(cache=True, inline="always")
def _dot(rows, j, y, offset):
    """Row j of a row-compressed matrix (:func:`.kernel.sparse_rows`) times y[offset:]."""
    idx, val, count = rows
    acc = 0.0
    for q in range(count[j]):
        acc += val[j, q] * y[offset + idx[j, q]]
    return acc


@numba.njit(cache=True, inline="always")
def _add(rows, j, scale, out, offset):
    """out[offset:] += scale · row j of a row-compressed matrix."""
    idx, val, count = rows
    for q in range(count[j]):
        out[offset + idx[j, q]] += scale * val[j, q]


@numba.njit(cache=True, inline="always")
def _switch(j, side, y, n, Db, half, kb, cb):
    """g_s of mesh j on flank ``side`` at state y (:mod:`.events`) [N]."""
    a = kb[j] * (side * _dot(Db, j, y, 0) - half[j])
    return min(a, a + cb[j] * side * _dot(Db, j, y, n))


@numba.njit(cache=True)
def _dense(y, h, k, p_dense, tau, out):
    """The continuous extension of the last step at θ = tau in [0, 1] (Shampine 1986)."""
    m = y.size
    for q in range(m):
        acc = 0.0
        for i in range(7):
            w = 0.0
            power = tau
            for r in range(4):
                w += p_dense[i, r] * power
                power *= tau
            acc += w * k[i, q]
        out[q] = y[q] + h * acc


@numba.njit(cache=True)
def _crossed(j, side, entry, y, n, Db, half, kb, cb):
    """True if mesh j's mode is no longer consistent at y: entry on ``side`` for a free mesh,
    exit from ``side`` for one in contact."""
    g = _switch(j, side, y, n, Db, half, kb, cb)
    return g > 0.0 if entry else g <= 0.0


@numba.njit(cache=True, _nrt=False)
def rhs(t, y, p, mode, out):
    (f_mean, f_exc, orders, grid, table, group, phases, gsum, half, kb, cb, trans, stiff, edge,
     preload, fric, ratio_w, t0, cv, f_step, tstep, slip, pre_angle, speed0, alpha, A, Db, Bb,
     Ds, Bs, Sw, Bw) = p  # fmt: skip
    n = f_mean.size
    speed = speed0 + alpha * t
    phase = speed0 * t + 0.5 * alpha * t * t
    rpm = speed * (30.0 / np.pi)
    for g in range(gsum.size):  # one sum per source DOF (f_exc's rows)
        gsum[g] = 0.0
    for h in range(orders.size):
        k = int(group[h])
        gsum[k] += _interp(rpm, grid, table[h]) * np.cos(orders[h] * phase + phases[h])
    s_step = _step(t, tstep)
    for i in range(n):  # explicit loops: no temporary arrays per call
        v = f_exc[0, i] * gsum[0]
        for g in range(1, gsum.size):
            v += f_exc[g, i] * gsum[g]
        out[n + i] = f_mean[i] + v + f_step[i] * s_step + _dot(A, i, y, 0)
        out[i] = y[n + i]
    for j in range(half.size):
        x = _dot(Db, j, y, 0)
        v = _dot(Db, j, y, n)
        b = half[j]
        f = 0.0
        if b == 0.0:
            f = kb[j] * x + cb[j] * v
        elif mode[j] != 0.0:  # frozen between located events (analysis/time/events.py)
            f = kb[j] * (x - mode[j] * b) + cb[j] * v
        if f != 0.0:
            _add(Bb, j, -f, out, n)
    for j in range(preload.size):
        d = _dot(Ds, j, y, 0)
        v = _dot(Ds, j, y, n)
        a = abs(d)
        s = 0
        while s < trans.shape[1] and a >= trans[j, s]:
            s += 1
        inner = 0.0 if s == 0 else trans[j, s - 1]
        torque = edge[j, s] + stiff[j, s] * (a - inner)
        torque = torque if d >= 0.0 else -torque
        torque += preload[j] * min(max(d / pre_angle, -1.0), 1.0)
        torque += fric[j, s] * min(max(v / slip, -1.0), 1.0)
        _add(Bs, j, -torque, out, n)
    for j in range(t0.size):
        rel = ratio_w[j] * speed + _dot(Sw, j, y, n)
        drag = -t0[j] * min(max(rel / slip, -1.0), 1.0) - cv[j] * rel
        _add(Bw, j, drag, out, n)


@numba.njit(cache=True)
def integrate(t0_, t1, y0, h0, rtol, atol, p, cap, a_tab, c_nodes, e_tab, p_dense, mode):
    """Accepted steps from t0_ to t1 with every contact switch located on the dense output:
    a step across which a mesh's mode stops being consistent (at its end or at a quarter, half
    or three quarters of it) is cut at the first crossing (bisection of g_s on the continuous
    extension), the state taken there, the mode switched.
    Returns samples, evaluation count, status (0 done, 1 a buffer full, -1 step vanished) and
    the events (t, mesh, side, kind 1 entry / 2 exit, approach speed, impact)."""
    half, kb, cb, Db = p[8], p[9], p[10], p[26]
    n = y0.size // 2
    m = y0.size
    ts = np.empty(cap)
    ys = np.empty((cap, m))
    ev = np.empty((cap, 6))
    n_ev = 0
    k = np.empty((7, m))
    y = y0.copy()
    t = t0_
    ts[0] = t
    for q in range(m):
        ys[0, q] = y[q]
    count = 1
    nfev = 0
    rhs(t, y, p, mode, k[0])
    nfev += 1
    h = h0
    stage = np.empty(m)
    y_new = np.empty(m)
    probe = np.empty(m)
    while t < t1 and count < cap and n_ev < cap:
        if t + h > t1:
            h = t1 - t
        rejected = False
        while True:
            for i in range(1, 7):
                for q in range(m):
                    acc = y[q]
                    for j in range(i):
                        acc += h * a_tab[i, j] * k[j, q]
                    stage[q] = acc
                rhs(t + c_nodes[i] * h, stage, p, mode, k[i])
                nfev += 1
            for q in range(m):  # row 6 of the tableau is the 5th-order solution (FSAL)
                y_new[q] = stage[q]
            acc = 0.0
            for q in range(m):
                e = 0.0
                for j in range(7):
                    e += e_tab[j] * k[j, q]
                sc = atol[q] + rtol * max(abs(y[q]), abs(y_new[q]))
                acc += (h * e / sc) ** 2
            norm = np.sqrt(acc / m)
            if norm <= 1.0:
                factor = 10.0 if norm == 0.0 else min(10.0, 0.9 * norm**-0.2)
                if rejected:
                    factor = min(1.0, factor)
                # the first contact switch inside the step, if any
                first, first_j, first_s = 2.0, -1, 0.0
                for j in range(half.size):
                    if half[j] == 0.0:
                        continue
                    for side in (1.0, -1.0):
                        entry = mode[j] == 0.0
                        if not entry and side != mode[j]:
                            continue
                        # the step's end and three interior points of its extension: a
                        # flight or a contact shorter than the step is not stepped over
                        lo, hi = 0.0, -1.0
                        for quarter in range(1, 5):
                            if quarter == 4:
                                for q in range(m):
                                    probe[q] = y_new[q]
                            else:
                                _dense(y, h, k, p_dense, 0.25 * quarter, probe)
                            if _crossed(j, side, entry, probe, n, Db, half, kb, cb):
                                hi = 0.25 * quarter
                                break
                            lo = 0.25 * quarter
                        if hi < 0.0:
                            continue
                        for _ in range(60):
                            mid = 0.5 * (lo + hi)
                            _dense(y, h, k, p_dense, mid, probe)
                            if _crossed(j, side, entry, probe, n, Db, half, kb, cb):
                                hi = mid
                            else:
                                lo = mid
                            if hi - lo <= 1e-14:
                                break
                        if hi < first:
                            first, first_j, first_s = hi, j, side
                if first_j >= 0:
                    _dense(y, h, k, p_dense, first, y_new)
                    t += first * h
                    for q in range(m):
                        y[q] = y_new[q]
                        ys[count, q] = y_new[q]
                    ts[count] = t
                    count += 1
                    v = first_s * _dot(Db, first_j, y, n)
                    ev[n_ev, 0] = t
                    ev[n_ev, 1] = first_j
                    ev[n_ev, 2] = first_s
                    if mode[first_j] == 0.0:
                        ev[n_ev, 3] = 1.0
                        ev[n_ev, 5] = 1.0 if cb[first_j] * v >= 0.0 else 0.0
                        mode[first_j] = first_s
                    else:
                        ev[n_ev, 3] = 2.0
                        ev[n_ev, 5] = 0.0
                        mode[first_j] = 0.0
                    ev[n_ev, 4] = v
                    n_ev += 1
                    rhs(t, y, p, mode, k[0])  # no FSAL across a switch
                    nfev += 1
                    break
                t += h
                for q in range(m):
                    y[q] = y_new[q]
                    k[0, q] = k[6, q]
                    ys[count, q] = y_new[q]
                ts[count] = t
                count += 1
                h *= factor
                break
            h *= max(0.2, 0.9 * norm**-0.2)
            rejected = True
            if h < 1e-15 * max(1.0, abs(t)):
                return ts[:count], ys[:count], nfev, -1, ev[:n_ev]
    return ts[:count], ys[:count], nfev, 0 if t >= t1 else 1, ev[:n_ev]
