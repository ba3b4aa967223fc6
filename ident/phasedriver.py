"""A C driver that runs a whole phase chain on the compiled RK4 step.

Python's share of a forward simulation was about half of its time: one call per chunk of
steps, a numpy scan of the chunk for the event, the Illinois refinement's calls one by one, and
the steps of a chunk computed past its event. This driver does the same work in C, in one call
for all phases of a manoeuvre: it steps the RK4 step of the CasADi-generated source (compiled
into the same library as `Integrator.step`), tests the event after every step, refines a
crossing by the Illinois method exactly as `shipident.simulation.illinois` does, and writes one row
(t, x) per step and per event. The step is split (`functions`) so that its parameter-only part
is computed once per phase, with the environment terms dropped in calm water; the split
performs the same floating-point operations as the plain step. The Python path in
`shipident.simulation._Run` remains for machines without a C compiler; tests/test_simulate.py
checks that both give the same rows.

Input buffer (float64), in this order: x0 [nx], p [np], e [ne], h, t0, the event tolerance
(s), the number of phases, 1 if e is all zero (calm water) else 0, then per phase u [nu], the
event's level and direction, the phase's step limit, and the event's indices ix, iu, iv
(ix >= 0: the state x[ix]; ix < 0: hypot(x[iu], x[iv])). Output: rows of (t, x), and `info` =
[failed phase, code (1: no event within the step limit, 2: non-finite state, 3: output
buffer full), time of the failure (s), then the row count after each phase].
"""

import ctypes

import casadi as ca
import numpy as np

SOURCE = r"""
/* ---- shipident phase driver (ident/phasedriver.py) ---- */
#include <string.h>
#define SI_NX {nx}
#define SI_NU {nu}
#define SI_NP {npar}
#define SI_NE {ne}
#define SI_NZ {nz}
#define SI_PH (SI_NU + 6)

static double si_g(const double* x, const double* ev) {{
  long long ix = (long long) ev[3];
  double g = ix >= 0 ? x[ix] : hypot(x[(long long) ev[4]], x[(long long) ev[5]]);
  return (g - ev[0]) * ev[1];
}}

/* One RK4 step from x with the parameter-only part z of the step (si_pre) precomputed. */
static void si_step(int calm, const double* x, const double* z, double* xf) {{
  const casadi_real* arg[{sz_arg}];
  casadi_real* res[{sz_res}];
  casadi_int iw[{sz_iw} + 1];
  casadi_real w[{sz_w} + 1];
  arg[0] = x; arg[1] = z;
  res[0] = xf;
  if (calm) si_core_calm(arg, res, iw, w, 0); else si_core(arg, res, iw, w, 0);
}}

static void si_pre_step(int calm, const double* u, const double* p, const double* e, double h,
                        double* z) {{
  const casadi_real* arg[{sz_arg}];
  casadi_real* res[{sz_res}];
  casadi_int iw[{sz_iw} + 1];
  casadi_real w[{sz_w} + 1];
  arg[0] = u; arg[1] = p; arg[2] = e; arg[3] = &h;
  res[0] = z;
  if (calm) si_pre_calm(arg, res, iw, w, 0); else si_pre(arg, res, iw, w, 0);
}}

/* Illinois regula falsi on theta in [0, 1], as shipident.simulation.illinois; xb holds the state at
   theta = 1 on entry and the state at the returned theta on exit. */
static double si_refine(int calm, const double* xk, const double* u, const double* p,
                        const double* e, double h, const double* ev, double ga, double gb,
                        double xtol, double* xb) {{
  double a = 0.0, b = 1.0, xc[SI_NX], zc[SI_NZ];
  int side = 0, it;
  if (gb == 0.0) return 1.0;
  for (it = 0; it < 100; it++) {{
    double c, lo, hi, gc;
    if (b - a <= xtol) break;
    c = b - gb * (b - a) / (gb - ga);
    lo = a + 0.05 * xtol;
    hi = b - 0.05 * xtol;
    if (lo > c) c = lo;
    if (hi < c) c = hi;
    si_pre_step(calm, u, p, e, c * h, zc);
    si_step(calm, xk, zc, xc);
    gc = si_g(xc, ev);
    if (gc >= 0) {{
      b = c; gb = gc;
      memcpy(xb, xc, sizeof xc);
      if (side == 1) ga /= 2;
      side = 1;
      if (gc == 0 || gc < 1e-15) break;
    }} else {{
      a = c; ga = gc;
      if (side == -1) gb /= 2;
      side = -1;
    }}
  }}
  return b;
}}

CASADI_SYMBOL_EXPORT long long shipident_run(const double* in, double* out, long long cap,
                                             double* info) {{
  const double *p = in + SI_NX, *e = p + SI_NP, *ph = e + SI_NE + 5;
  double h = e[SI_NE], t = e[SI_NE + 1], xtol = e[SI_NE + 2], x[SI_NX], z[SI_NZ];
  long long nph = (long long) e[SI_NE + 3], row = 0, j, k, i;
  int calm = e[SI_NE + 4] != 0;
  memcpy(x, in, sizeof x);
  for (j = 0; j < nph; j++) {{
    const double *u = ph + j * SI_PH, *ev = u + SI_NU, *xk = x;
    long long n_max = (long long) ev[2];
    double gp = si_g(x, ev);
    si_pre_step(calm, u, p, e, h, z);
    for (k = 0; k < n_max; k++, row++) {{
      double *r = out + row * (SI_NX + 1), g;
      if (row >= cap) {{ info[0] = j; info[1] = 3; info[2] = t + k * h; return -1; }}
      si_step(calm, xk, z, r + 1);
      r[0] = t + (k + 1) * h;
      for (i = 0; i < SI_NX; i++)
        if (!isfinite(r[1 + i])) {{ info[0] = j; info[1] = 2; info[2] = t + k * h; return -1; }}
      g = si_g(r + 1, ev);
      if (gp < 0 && g >= 0) {{  /* crossed on this step: its row becomes the event row */
        double xb[SI_NX], theta;
        memcpy(xb, r + 1, sizeof xb);
        theta = si_refine(calm, xk, u, p, e, h, ev, gp, g, xtol / h, xb);
        r[0] = t + k * h + theta * h;
        memcpy(r + 1, xb, sizeof xb);
        memcpy(x, xb, sizeof xb);
        t = r[0];
        row++;
        break;
      }}
      gp = g;
      xk = r + 1;
    }}
    if (k == n_max) {{ info[0] = j; info[1] = 1; info[2] = t + n_max * h; return -1; }}
    info[3 + j] = row;
  }}
  return row;
}}
"""


def functions(step):
    """The step split for the driver: `si_pre(u, p, e, h) -> z`, the part of the RK4 step
    `step` that depends neither on the state nor on anything that changes within a phase, and
    `si_core(x, z) -> x_next`, the rest (casadi.extract_parametric: the same operations on the
    same values, so z is computed once per phase and the step is unchanged); and the same pair
    with e = 0 substituted (`si_pre_calm`, `si_core_calm`; no current, wind or waves and the
    default depth, `shipident.simulation._env_vector`): CasADi folds the terms that vanish there
    (x * 0 -> 0, x + 0 -> x), 14 % of the step's operations for KVLCC2 L7, and the step is
    the general one evaluated at e = 0."""
    x, u, p, e, h = (ca.SX.sym(n, step.size1_in(i)) for i, n in enumerate("xupeh"))
    out = []
    for suffix, env in (("", e), ("_calm", ca.DM.zeros(e.numel()))):
        expr, syms, values = ca.extract_parametric(step(x, u, p, env, h), ca.vertcat(u, p, e, h),
                                                   {"extract_trivial": True})
        z = ca.vertcat(*syms)
        out += [ca.Function(f"si_pre{suffix}", [u, p, e, h], [ca.vertcat(*values)]),
                ca.Function(f"si_core{suffix}", [x, z], [expr])]
    return out


def source(step, funcs):
    """The driver's C source for the step Function `step` (x, u, p, e, h) -> x_next and its
    split `funcs` (from `functions`), to be compiled with their generated code."""
    nz = max(f.size1_out(0) for f in funcs)
    return SOURCE.format(nx=step.size1_in(0), nu=step.size1_in(1), npar=step.size1_in(2),
                         ne=step.size1_in(3), nz=max(nz, 1),
                         sz_arg=max(max(f.sz_arg() for f in funcs), 4),
                         sz_res=max(max(f.sz_res() for f in funcs), 1),
                         sz_iw=max(f.sz_iw() for f in funcs), sz_w=max(f.sz_w() for f in funcs))


class PhaseDriver:
    """`shipident_run` of a compiled library, called through ctypes with reused buffers.

    `run(x0, p, e, h, t0, xtol, phases)` with phases a list of (u, level, direction, n_max,
    ix, iu, iv); returns (rows, info) where rows is an (n, 1 + nx) array (a copy) of (t, x),
    or (None, info) when a phase failed. Not thread-safe (one buffer per instance), like
    FastCall."""

    def __init__(self, lib_path, nx, nu):
        fn = ctypes.CDLL(lib_path).shipident_run
        fn.restype = ctypes.c_longlong
        fn.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_longlong, ctypes.c_void_p]
        self.fn, self.nx, self.nu = fn, nx, nu
        self._in = self._out = self._info = None

    def _grow(self, size, nph, cap):
        # Buffers are reused between calls (allocating 100 kB per run costs more than the
        # copy of the rows); their addresses are taken once.
        if self._in is None or self._in.size < size or self._info.size < 3 + nph:
            self._in, self._info = np.zeros(size), np.zeros(3 + nph)
            self._in_ptr, self._info_ptr = self._in.ctypes.data, self._info.ctypes.data
        if self._out is None or self._out.shape[0] < cap:
            self._out = np.empty((cap, self.nx + 1))
            self._out_ptr = self._out.ctypes.data

    def run(self, x0, p, e, h, t0, xtol, phases):
        nph, nu = len(phases), self.nu
        cap = sum(ph[3] for ph in phases) + nph
        self._grow(self.nx + p.size + e.size + 5 + nph * (nu + 6), nph, cap)
        buf = self._in
        a = self.nx
        buf[:a] = x0
        buf[a:a + p.size] = p
        a += p.size
        buf[a:a + e.size] = e
        a += e.size
        buf[a:a + 5] = (h, t0, xtol, nph, 0.0 if e.any() else 1.0)
        a += 5
        for u, *ev in phases:
            buf[a:a + nu] = u
            buf[a + nu:a + nu + 6] = ev
            a += nu + 6
        n = self.fn(self._in_ptr, self._out_ptr, cap, self._info_ptr)
        info = self._info[:3 + nph].copy()
        return (self._out[:n].copy() if n >= 0 else None), info
