"""MATLAB/Octave export: a folder of ``.m`` functions of a derived model.

:func:`to_matlab` writes, for a model whose identifier is ``<id>`` (its name
made a MATLAB name: ``eversion_robot_complete_system``):

=====================  =====================================================
``<id>_params.m``      ``p = <id>_params()``: a struct, one field per
                       parameter (the thesis' names), with its value, unit
                       and description in a comment
``<id>_x0.m``          ``x0 = <id>_x0()``: the start values of the states
``<id>_inputs.m``      ``u = <id>_inputs(t, p)``: the inputs (constants or
                       expressions of ``t``)
``<id>_rhs.m``         ``dx = <id>_rhs(t, x, u, p, mode)``: the state
                       equations, one block per stick/slip mode, in the form
                       and names lineargraph prints them
``<id>_jac.m``         ``J = <id>_jac(t, x, u, p, mode)``: ``d(dx)/dx``
``<id>_outputs.m``     ``y = <id>_outputs(t, x, u, p, mode)``
``<id>_events.m``      ``[value, isterminal, direction] = <id>_events(t, x,
                       u, p, mode)``: the friction guards (positive while
                       the mode holds)
``<id>_settle.m``      ``[mode, x] = <id>_settle(t, x, u, p, mode)``: the
                       mode logic at a switch (and at the start)
``<id>_run.m``         ``[t, x, y, events] = <id>_run(t_end)``: the driver
                       (``ode45``/``ode15s`` with the friction events)
``Contents.m``         what the files are and how to run them
=====================  =====================================================

Everything is read from :func:`lineargraph.export.hybrid.describe`; nothing
is derived here.  Expressions are printed by sympy's Octave printer
(:func:`sympy.printing.octave.octave_code`) with scalar operators (``*``,
``/``, ``^``: every quantity is a scalar), common subexpressions of a mode's
block pulled out as ``tmp1, tmp2 ...`` when they occur more than once.

The mode
--------
``mode`` is a struct with ``stuck`` (logical row, one entry per friction
element in the order of ``<id>_settle``'s help) and ``dir`` (the sliding
directions, +1 or -1; 0 for a stuck element).  A model without friction has
one mode (``mode`` may be left out).

Examples
--------
>>> import tempfile, pathlib
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
>>> s.resistor("R", "a", "b", 1e3); s.capacitor("C", "b", value=1e-6)
>>> folder = to_matlab(s, pathlib.Path(tempfile.mkdtemp()) / "rc")
>>> sorted(f.name for f in folder.iterdir())[:3]
['Contents.m', 'rc_events.m', 'rc_inputs.m']
>>> print((folder / "rc_rhs.m").read_text().split("% the state equations")[1].strip())
dx = zeros(1, 1);
dx(1) = -V_C/(C*R) + Vs/(C*R);  % dV_C/dt
end
"""

from pathlib import Path
import os
import re

import sympy as sp
from sympy.printing.codeprinter import PrintMethodNotImplementedError
from sympy.printing.octave import known_fcns_src1, known_fcns_src2, octave_code

from .. import __version__
from .._api import checked_arguments, expect
from ..exceptions import ArgumentError, ModelError
from ..core.classification import t as T_SYMBOL
from .hybrid import source_of, describe

__all__ = ["to_matlab", "matlab_names"]

#: MATLAB's keywords (``iskeyword``) and Octave's
_KEYWORDS = {
    "break", "case", "catch", "classdef", "continue", "else", "elseif", "end", "for",
    "function", "global", "if", "otherwise", "parfor", "persistent", "return", "spmd",
    "switch", "try", "while", "do", "until", "unwind_protect", "unwind_protect_cleanup",
    "end_try_catch", "endif", "endfor", "endwhile", "endfunction", "endswitch", "methods",
    "properties", "events", "enumeration"}
#: names the generated code uses itself (its variables and the functions it calls)
_RESERVED = {
    "t", "x", "u", "p", "mode", "dx", "J", "y", "value", "isterminal", "direction", "key",
    "xs", "x_in", "F", "v", "nf", "static", "released", "iter", "k", "i", "j", "I", "e", "pi",
    "eps", "Inf", "inf", "NaN", "nan", "NA", "true", "false", "zeros", "ones", "sum", "abs",
    "sign", "error", "isempty", "nargin", "struct", "numel", "exp", "log", "sqrt", "min",
    "max", "mod", "ans"}
_RESERVED |= set(known_fcns_src1) | set(known_fcns_src2.values())
_MAX_NAME = 63  # MATLAB's namelengthmax
_VALID = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def _sanitize(name):
    out = re.sub(r"[^A-Za-z0-9_]+", "_", str(name)).strip("_")
    out = re.sub(r"__+", "_", out)
    if not out or not out[0].isalpha():
        out = "x_" + out if out else "x"
    if out in _KEYWORDS or out in _RESERVED:
        out += "_"
    return out[:_MAX_NAME]


def matlab_names(names):
    """A valid MATLAB identifier for each name, refusing two names that
    become the same one.

    Parameters
    ----------
    names : iterable of str
        The names (states, inputs, parameters ...), all distinct.

    Returns
    -------
    dict
        Name -> MATLAB identifier (``"dx/dt"`` -> ``"dx_dt"``; a MATLAB
        keyword or a name the generated code uses itself, such as ``end``,
        ``t`` or ``pi``, gets a trailing ``_``).

    Raises
    ------
    ModelError
        When two names become the same identifier, naming both.

    Examples
    --------
    >>> matlab_names(["i_L", "dx/dt", "end", "2a"])
    {'i_L': 'i_L', 'dx/dt': 'dx_dt', 'end': 'end_', '2a': 'x_2a'}
    >>> matlab_names(["a.b", "a_b"])
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ModelError: the names 'a.b' and 'a_b' are both 'a_b' in MATLAB; rename one of them
    """
    out, seen = {}, {}
    for n in names:
        m = _sanitize(n)
        if m in seen and seen[m] != n:
            raise ModelError(f"the names {seen[m]!r} and {n!r} are both {m!r} in MATLAB; rename "
                             "one of them")
        seen[m] = n
        out[n] = m
    return out


# ------------------------------------------------------------------ printing
def _scalar(code):
    """The Octave printer's element-wise operators as the scalar ones (every
    quantity of the generated code is a scalar): ``a.*b`` -> ``a*b``."""
    return code.replace(".*", "*").replace("./", "/").replace(".^", "^")


class _Printer:
    """Prints expressions with the model's MATLAB names."""

    def __init__(self, d):
        self.d = d
        syms = [q.symbol for q in (*d.states, *d.inputs, *d.parameters)]
        syms += [f.direction for f in d.friction]
        names = matlab_names([str(s) for s in syms] + [str(T_SYMBOL)])
        names[str(T_SYMBOL)] = "t"  # time is the functions' argument t
        self.name = {s: sp.Symbol(names[str(s)]) for s in syms}
        self.name[T_SYMBOL] = sp.Symbol("t")
        self.used = {str(v) for v in self.name.values()}

    def of(self, q):
        """The MATLAB name of a quantity (or symbol)."""
        return str(self.name[getattr(q, "symbol", q)])

    def expr(self, e, what):
        e = sp.sympify(e)
        e = e.replace(lambda a: isinstance(a, sp.Heaviside), lambda a: a.rewrite(sp.Piecewise))
        e = e.xreplace(self.name)
        try:
            return _scalar(octave_code(e))
        except PrintMethodNotImplementedError as exc:
            raise ModelError(f"model {self.d.name!r}: {what} = {e} uses a function MATLAB does "
                             f"not have ({str(exc).splitlines()[0]})") from None

    def block(self, assignments, indent="", cse=True):
        """Lines ``target = expr;  % comment`` for ``[(target, expr, comment, what)]``,
        with the repeated subexpressions pulled out when ``cse``."""
        exprs = [sp.sympify(e).xreplace(self.name) for _, e, _, _ in assignments]
        lines = []
        if cse and exprs:
            taken = set(self.used)

            def tmps():
                k = 0
                while True:
                    k += 1
                    if f"tmp{k}" not in taken:
                        yield sp.Symbol(f"tmp{k}")

            reps, exprs = sp.cse(exprs, symbols=(sp.Dummy() for _ in iter(int, 1)),
                                 optimizations=None)
            # only sums get a name (an effective mass J1*n^2 + J2 + m*rho^2, say): a
            # product or a power stays in the line, as lineargraph prints it
            back, names, fresh = {}, {}, tmps()
            for s, sub in reps:
                sub = sub.xreplace(back).xreplace(names)
                if isinstance(sub, sp.Add):
                    names[s] = next(fresh)
                    lines.append(f"{indent}{names[s]} = {self.expr(sub, str(names[s]))};")
                elif isinstance(sub, sp.Pow) and isinstance(sub.base, sp.Add):
                    tmp = next(fresh)  # 1/(J1*n^2 + J2 + m*rho^2): the sum is named
                    lines.append(f"{indent}{tmp} = {self.expr(sub.base, str(tmp))};")
                    back[s] = tmp ** sub.exp
                else:
                    back[s] = sub
            exprs = [e.xreplace(back).xreplace(names) for e in exprs]
        for (target, _, comment, what), e in zip(assignments, exprs):
            lines.append(f"{indent}{target} = {self.expr(e, what)};" +
                         (f"  % {comment}" if comment else ""))
        return lines


def _unit(q):
    return f"[{q.unit}] " if q.unit else ""


def _key_comment(d, stuck):
    if not d.friction:
        return ""
    if not stuck:
        return "all friction elements slide"
    return "stuck: " + ", ".join(sorted(stuck))


def _keys(d):
    """(key number, stuck set) of every mode, by key."""
    out = []
    for stuck in d.modes:
        k = sum(2 ** i for i, f in enumerate(d.friction) if f.name in stuck)
        out.append((k, stuck))
    return sorted(out)


class _Writer:
    def __init__(self, d, ident):
        self.d, self.id, self.pr = d, ident, _Printer(d)
        self.nx, self.nu, self.ny, self.nf = (len(d.states), len(d.inputs), len(d.outputs),
                                              len(d.friction))

    # --------------------------------------------------------- shared pieces
    def header(self, name, signature, summary, body):
        lines = [f"function {signature}", f"%{name.upper()}  {summary}"]
        lines += [f"%   {b}" if b else "%" for b in body]
        lines.append(f"%   Exported by lineargraph {__version__} from the model "
                     f"{self.d.name!r}; see Contents.m.")
        return lines

    def unpack(self, exprs, *, states_from="x", indent=""):
        """The lines naming the states, inputs, parameters and directions the
        expressions use."""
        free = set()
        for e in exprs:
            free |= sp.sympify(e).free_symbols
        lines = []
        for i, q in enumerate(self.d.states):
            if q.symbol in free:
                lines.append(f"{indent}{self.pr.of(q)} = {states_from}({i + 1});  % {_unit(q)}"
                             f"{q.description}")
        for i, q in enumerate(self.d.inputs):
            if q.symbol in free:
                lines.append(f"{indent}{self.pr.of(q)} = u({i + 1});  % {_unit(q)}{q.description}")
        ps = [f"{self.pr.of(q)} = p.{self.pr.of(q)};" for q in self.d.parameters
              if q.symbol in free]
        for k in range(0, len(ps), 6):  # the parameters, six to a line
            lines.append(indent + " ".join(ps[k:k + 6]))
        for i, f in enumerate(self.d.friction):
            if f.direction in free:
                lines.append(f"{indent}{self.pr.of(f.direction)} = mode.dir({i + 1});  % sliding "
                             f"direction of friction element {f.name!r} (+1 or -1)")
        return lines

    def key_line(self):
        return ["key = sum(mode.stuck .* 2 .^ (0:numel(mode.stuck) - 1));  % the mode's number"]

    def per_mode(self, body_of, what):
        """A ``switch`` over the modes (or the one block of a plain ODE):
        ``body_of(mode) -> lines``."""
        d = self.d
        if not d.friction:
            return body_of(d.mode())
        lines = self.key_line() + ["switch key"]
        for k, stuck in _keys(d):
            lines.append(f"  case {k}  % {_key_comment(d, stuck)}")
            m = d.modes[stuck]
            if m is None:
                msg = d.unavailable[stuck].replace("'", "''")
                lines.append(f"    error('{self.id}_{what}: %s', '{msg}');")
            else:
                lines += ["    " + ln for ln in body_of(m)]
        lines += ["  otherwise", f"    error('{self.id}_{what}: no mode %d', key);", "end"]
        return lines

    # ------------------------------------------------------------- the files
    def params(self):
        d = self.d
        lines = self.header(f"{self.id}_params", f"p = {self.id}_params()",
                            f"the parameters of {d.name!r}, in SI units.",
                            ["p = " + f"{self.id}_params() returns a struct with one field per "
                             "parameter;", "change a field to change the value."])
        lines.append("p = struct();")
        for q in d.parameters:
            lines.append(f"p.{self.pr.of(q)} = {q.value!r};  % {_unit(q)}{q.description}")
        return lines + ["end"]

    def x0(self):
        d = self.d
        lines = self.header(f"{self.id}_x0", f"x0 = {self.id}_x0()",
                            "the start values of the states (a column).", [])
        lines.append(f"x0 = zeros({self.nx}, 1);")
        for i, q in enumerate(d.states):
            lines.append(f"x0({i + 1}) = {float(q.value)!r};  % {q.name} {_unit(q)}"
                         f"{q.description}")
        return lines + ["end"]

    def inputs(self):
        d = self.d
        lines = self.header(f"{self.id}_inputs", f"u = {self.id}_inputs(t, p)",
                            "the inputs at time t (a column).", ["p: " + f"{self.id}_params()."])
        exprs = [q.signal if q.signal is not None else sp.Float(q.value) for q in d.inputs]
        lines += self.unpack(exprs)
        lines.append(f"u = zeros({self.nu}, 1);")
        for i, (q, e) in enumerate(zip(d.inputs, exprs)):
            code = repr(q.value) if q.signal is None else self.pr.expr(e, f"input {q.name}")
            lines.append(f"u({i + 1}) = {code};  % {q.name} {_unit(q)}{q.description}")
        return lines + ["end"]

    def _signature_doc(self):
        d = self.d
        out = ["t: time [s]; x: the states (a column):"]
        out += [f"  x({i + 1}) {q.name} {_unit(q)}{q.description}" for i, q in enumerate(d.states)]
        out.append(f"u: the inputs ({self.id}_inputs):")
        out += [f"  u({i + 1}) {q.name} {_unit(q)}{q.description}" for i, q in enumerate(d.inputs)]
        out.append(f"p: the parameters ({self.id}_params).")
        if d.friction:
            out.append(f"mode: the stick/slip mode (struct with stuck, dir; see {self.id}_settle).")
        return out

    def rhs(self):
        d = self.d

        def body(m):
            exprs = list(m.derivatives)
            ls = self.unpack(exprs)
            held = {s for s in m.held}
            ls.append("% the state equations")
            ls.append(f"dx = zeros({self.nx}, 1);")
            rows = []
            for i, (q, e) in enumerate(zip(d.states, exprs)):
                note = f"d{q.name}/dt"
                if q.symbol in held:
                    note += f" (held at {m.held[q.symbol]} in this mode)"
                rows.append((f"dx({i + 1})", e, note, f"d{q.name}/dt"))
            return ls + self.pr.block(rows)

        lines = self.header(f"{self.id}_rhs", f"dx = {self.id}_rhs(t, x, u, p, mode)",
                            f"the state equations dx/dt = f(t, x, u) of {d.name!r}.",
                            self._signature_doc())
        return lines + self.per_mode(body, "rhs") + ["end"]

    def jac(self):
        d = self.d
        xs = [q.symbol for q in d.states]

        def body(m):
            J = m.jacobian(xs)
            rows = [(f"J({i + 1}, {j + 1})", J[i, j], f"d(d{d.states[i].name}/dt)/d"
                     f"{d.states[j].name}", "the Jacobian")
                    for i in range(self.nx) for j in range(self.nx) if J[i, j] != 0]
            ls = self.unpack([r[1] for r in rows])
            ls.append(f"J = zeros({self.nx}, {self.nx});")
            return ls + self.pr.block(rows)

        lines = self.header(f"{self.id}_jac", f"J = {self.id}_jac(t, x, u, p, mode)",
                            "the Jacobian d(dx/dt)/dx of the state equations.",
                            self._signature_doc())
        return lines + self.per_mode(body, "jac") + ["end"]

    def outputs(self):
        d = self.d

        def body(m):
            rows = [(f"y({i + 1})", e, q.name, f"output {q.name}")
                    for i, (q, e) in enumerate(zip(d.outputs, m.outputs))]
            ls = self.unpack([r[1] for r in rows])
            ls.append(f"y = zeros({self.ny}, 1);")
            return ls + self.pr.block(rows)

        doc = self._signature_doc() + ["The outputs: " + (", ".join(
            f"y({i + 1}) {q.name}" for i, q in enumerate(d.outputs)) or "none")]
        lines = self.header(f"{self.id}_outputs", f"y = {self.id}_outputs(t, x, u, p, mode)",
                            "the outputs.", doc)
        return lines + self.per_mode(body, "outputs") + ["end"]

    def events(self):
        d = self.d
        dirs = {f.name: f.direction for f in d.friction}

        def body(m):
            rows = []
            for ev in d.events(m.stuck, dirs):
                i = [f.name for f in d.friction].index(ev.element)
                k = 2 * i + (2 if ev.kind == "break-" else 1)
                what = {"stop": f"{ev.element} stops (its velocity reaches zero)",
                        "break+": f"{ev.element} breaks away, sliding in +",
                        "break-": f"{ev.element} breaks away, sliding in -"}[ev.kind]
                rows.append((f"value({k})", ev.guard, what, f"the guard of {ev.element}"))
            ls = self.unpack([r[1] for r in rows])
            return ls + self.pr.block(rows, cse=False)

        doc = self._signature_doc() + [
            "value: the guards, positive while the mode holds; the event when one reaches 0.",
            "Friction element k has the entries 2k-1 and 2k: when it slides, 2k-1 is its",
            "stop guard (dir*velocity) and 2k is 1 (unused); when it is stuck, 2k-1 and 2k",
            "are F_static - F and F_static + F (break-away in + and in -).",
            "The ode solvers' Events function: @(t, x) " +
            f"{self.id}_events(t, x, {self.id}_inputs(t, p), p, mode)."]
        lines = self.header(f"{self.id}_events",
                            f"[value, isterminal, direction] = {self.id}_events(t, x, u, p, mode)",
                            "the stick/slip event guards of the mode.", doc)
        lines += [f"value = ones({2 * self.nf}, 1);", f"isterminal = ones({2 * self.nf}, 1);",
                  f"direction = -ones({2 * self.nf}, 1);  % each guard falling to zero"]
        if d.friction:
            lines += self.per_mode(body, "events")
        return lines + ["end"]

    def settle(self):
        d = self.d
        names = [f.name for f in d.friction]
        doc = ["[mode, x] = " + f"{self.id}_settle(t, x, u, p) is the mode at the start: an",
               "element whose velocity is exactly zero is stuck, the others slide in the",
               "direction of their velocity; then the mode is settled as below.",
               "[mode, x] = " + f"{self.id}_settle(t, x, u, p, mode) settles a candidate mode "
               "at a switch",
               "(the element that stopped stuck, the one that broke away sliding): the held",
               "states are set to their values in the mode; then the first stuck element",
               "whose constraint force F has |F| >= its static limit is released, sliding in",
               "the direction of F, and so on until none breaks away.",
               "The friction elements (the entries of mode.stuck and mode.dir): " +
               (", ".join(f"{i + 1} {n}" for i, n in enumerate(names)) or "none") + "."]
        lines = self.header(f"{self.id}_settle", f"[mode, x] = {self.id}_settle(t, x, u, p, mode)",
                            "the consistent stick/slip mode (lineargraph's mode logic).", doc)
        nf = self.nf
        lines.append(f"nf = {nf};")
        if not d.friction:
            return lines + ["mode = struct('stuck', false(1, 0), 'dir', zeros(1, 0));", "end"]
        m0 = d.mode()
        vel = [m0.velocity[n] for n in names]
        lines += ["if nargin < 5", "  % the start: stuck where the velocity is exactly zero"]
        lines += ["  " + ln for ln in self.unpack(vel)]
        lines.append(f"  v = zeros(1, {nf});")
        lines += self.pr.block([(f"  v({i + 1})", e, f"sliding velocity of {n}", f"velocity of "
                                f"{n}") for i, (n, e) in enumerate(zip(names, vel))], cse=False)
        lines += ["  mode = struct('stuck', v == 0, 'dir', sign(v));", "end"]
        static = ", ".join(f"p.{self.pr.of(f.static)}" for f in d.friction)
        lines += [f"static = [{static}];  % the static (break-away) limits",
                  "x_in = x;", "for iter = 1:(2 * nf + 2)", "  xs = x_in;"]

        def body(m):
            ls = []
            idx = {q.symbol: i for i, q in enumerate(d.states)}
            held = list(m.held.items())
            if held:
                ls.append("% the held states, at their values in this mode")
                ls += self.unpack([g for _, g in held], states_from="x_in")
                ls += self.pr.block([(f"xs({idx[s] + 1})", g, f"{s} held", f"held {s}")
                                     for s, g in held], cse=False)
            forces = [(names.index(n), m.force[n]) for n in names if n in m.stuck]
            ls.append(f"F = zeros(1, {nf});")
            if forces:
                ls.append("% the constraint forces of the stuck elements")
                ls += self.unpack([e for _, e in forces], states_from="xs")
                ls += self.pr.block([(f"F({i + 1})", e, f"constraint force of {names[i]}",
                                      f"force of {names[i]}") for i, e in forces], cse=False)
            return ls

        lines += ["  " + ln for ln in self.per_mode(body, "settle")]
        lines += ["  released = false;",
                  "  for k = 1:nf",
                  "    if mode.stuck(k) && abs(F(k)) >= static(k)",
                  "      mode.stuck(k) = false;",
                  "      if F(k) > 0, mode.dir(k) = 1; else, mode.dir(k) = -1; end",
                  "      released = true;",
                  "      break;",
                  "    end",
                  "  end",
                  "  if ~released",
                  "    mode.dir(mode.stuck) = 0;",
                  "    x = xs;",
                  "    return;",
                  "  end",
                  "end",
                  f"error('{self.id}_settle: no consistent stick/slip mode at t = %g s', t);",
                  "end"]
        return lines

    def run(self):
        i = self.id
        d = self.d
        doc = [f"[t, x, y, events] = {i}_run(t_end) integrates from 0 to t_end [s] with the",
               f"parameters of {i}_params and the start values of {i}_x0;",
               f"{i}_run(t_end, p, x0, opts) with your own (empty for the defaults).",
               "t: the times (a column); x: the states, one column each (the order of",
               f"{i}_x0); y: the outputs; events: a struct array (t, element, kind: 'stop',",
               "'break+' or 'break-'); info: solver, stiff, RelTol, AbsTol.",
               "opts: RelTol (1e-8), AbsTol (1e-10), solver ('ode45' or 'ode15s'; by default",
               "ode15s when the model is stiff: max|Re(eig(J))| * t_end > 1e4 at the start,",
               "ode45 otherwise; in Octave always ode45: Octave 7's ode15s (SUNDIALS IDA)",
               "fails its error test at tolerances below about 1e-6), csv (a file name prefix:",
               "writes <prefix>_trajectory.csv and <prefix>_events.csv).",
               "Each friction event found by the solver is located again to the solver's",
               "tolerance (Octave's ode45 locates events by linear interpolation only), the",
               f"mode settled ({i}_settle) and the integration restarted from there."]
        lines = self.header(f"{i}_run", f"[t, x, y, events, info] = {i}_run(t_end, p, x0, opts)",
                            f"simulate {d.name!r}.", doc)
        lines += [
            f"if nargin < 2 || isempty(p), p = {i}_params(); end",
            f"if nargin < 3 || isempty(x0), x0 = {i}_x0(); end",
            "if nargin < 4 || isempty(opts), opts = struct(); end",
            "rtol = 1e-8; atol = 1e-10;",
            "if isfield(opts, 'RelTol'), rtol = opts.RelTol; end",
            "if isfield(opts, 'AbsTol'), atol = opts.AbsTol; end",
            "is_octave = exist('OCTAVE_VERSION', 'builtin') ~= 0;",
            "warning('off', 'integrate_adaptive:unexpected_termination');  % Octave, at an event",
            "x0 = x0(:);",
            f"u0 = {i}_inputs(0, p);",
            f"[mode, xc] = {i}_settle(0, x0, u0, p);",
            "% stiff: an explicit solver would need more than about 1e4 steps for stability",
            f"lam = eig({i}_jac(0, xc, u0, p, mode));",
            "stiff = max([0; abs(real(lam))]) * t_end > 1e4;",
            "if isfield(opts, 'solver')",
            "  solver = opts.solver;",
            "elseif stiff && ~is_octave",
            "  solver = 'ode15s';",
            "else",
            "  solver = 'ode45';  % and in Octave, whose ode15s fails at tight tolerances",
            "end",
            "info = struct('solver', solver, 'stiff', stiff, 'RelTol', rtol, 'AbsTol', atol);",
            "events = struct('t', {}, 'element', {}, 'kind', {});",
            f"names = {{{', '.join(repr(f.name) for f in d.friction)}}};".replace('"', "'"),
            "t = 0; x = xc.'; modes = {mode};",
            "t0 = 0;",
            "while t0 < t_end",
            f"  f = @(tt, xx) {i}_rhs(tt, xx, {i}_inputs(tt, p), p, mode);",
            f"  o = odeset('RelTol', rtol, 'AbsTol', atol, 'Jacobian', @(tt, xx) {i}_jac(tt, xx, "
            f"{i}_inputs(tt, p), p, mode));",
            "  if isempty(names)",
            "    [ts, xs] = feval(solver, f, [t0, t_end], xc, o);",
            "    te = [];",
            "  else",
            f"    g = @(tt, xx) {i}_events(tt, xx, {i}_inputs(tt, p), p, mode);",
            "    o = odeset(o, 'Events', g);",
            "    [ts, xs, te, xe, ie] = feval(solver, f, [t0, t_end], xc, o);",
            "  end",
            "  if isempty(te)",
            "    t = [t; ts(2:end)]; x = [x; xs(2:end, :)];",
            "    modes = [modes; repmat({mode}, numel(ts) - 1, 1)];",
            "    break;",
            "  end",
            "  % the first event, located again from the last step before it",
            "  [te, k] = min(te); k = ie(k);",
            "  before = find(ts < te & ts >= t0);",
            "  ta = ts(before(end)); xa = xs(before(end), :).';",
            "  [te, xe] = locate(solver, f, g, k, ta, xa, te, t_end, rtol, atol);",
            "  t = [t; ts(before(2:end)); te]; x = [x; xs(before(2:end), :); xe.'];",
            "  modes = [modes; repmat({mode}, numel(before), 1)];",
            "  el = ceil(k / 2);",
            "  if mode.stuck(el)",
            "    mode.stuck(el) = false;",
            "    if mod(k, 2) == 1, kind = 'break+'; mode.dir(el) = 1; else, kind = 'break-'; "
            "mode.dir(el) = -1; end",
            "  else",
            "    kind = 'stop'; mode.stuck(el) = true;",
            "  end",
            "  events(end + 1) = struct('t', te, 'element', names{el}, 'kind', kind);",
            f"  [mode, xc] = {i}_settle(te, xe, {i}_inputs(te, p), p, mode);",
            "  t = [t; te]; x = [x; xc.']; modes = [modes; {mode}];",
            "  t0 = te;",
            "end",
            f"y = zeros(numel(t), {self.ny});",
            "for r = 1:numel(t)",
            f"  y(r, :) = {i}_outputs(t(r), x(r, :).', {i}_inputs(t(r), p), p, modes{{r}}).';",
            "end",
            "if isfield(opts, 'csv')",
            "  write_csv(opts.csv, t, x, y, events);",
            "end",
            "end",
            "",
            "function [tb, xb] = locate(solver, f, g, k, ta, xa, te, t_end, rtol, atol)",
            "% The zero of guard k between ta (before the event) and the solver's event time",
            "% te, by the Illinois method, the states integrated from ta by the solver.",
            "o = odeset('RelTol', rtol, 'AbsTol', atol);",
            "ga = guard(g, k, ta, xa);",
            "xe = advance(solver, f, ta, xa, te, o);",
            "tb = te; xb = xe; gb = guard(g, k, tb, xb);",
            "grow = 0;",
            "while gb > 0 && tb < t_end && grow < 60  % the zero is past te: bracket it",
            "  tb = min(t_end, tb + max(te - ta, 1e-12) * 2 ^ grow); grow = grow + 1;",
            "  xb = advance(solver, f, ta, xa, tb, o); gb = guard(g, k, tb, xb);",
            "end",
            "if gb > 0, tb = te; xb = xe; return; end  % no zero found: the solver's event",
            "lo = ta; glo = ga; side = 0;",
            "for it = 1:100",
            "  if tb - lo <= 4 * eps(max(1, abs(tb))), break; end",
            "  tc = tb - gb * (tb - lo) / (gb - glo);",
            "  if ~(tc > lo && tc < tb), tc = (lo + tb) / 2; end",
            "  xc = advance(solver, f, ta, xa, tc, o); gc = guard(g, k, tc, xc);",
            "  if gc > 0",
            "    lo = tc; glo = gc;",
            "    if side == -1, gb = gb / 2; end",
            "    side = -1;",
            "  else",
            "    tb = tc; xb = xc; gb = gc;",
            "    if side == 1, glo = glo / 2; end",
            "    side = 1;",
            "  end",
            "  if gc == 0, break; end",
            "end",
            "end",
            "",
            "function x1 = advance(solver, f, ta, xa, t1, o)",
            "if t1 <= ta, x1 = xa; return; end",
            "[~, xs] = feval(solver, f, [ta, t1], xa, o);",
            "x1 = xs(end, :).';",
            "end",
            "",
            "function v = guard(g, k, t, x)",
            "value = g(t, x);",
            "v = value(k);",
            "end",
            "",
            "function write_csv(prefix, t, x, y, events)",
            "fid = fopen([prefix, '_trajectory.csv'], 'w');",
            f"fprintf(fid, '%s\\n', '{self.csv_header()}');",
            "fprintf(fid, [repmat('%.17g,', 1, size(x, 2) + size(y, 2)), '%.17g\\n'], [t, x, y].');",
            "fclose(fid);",
            "fid = fopen([prefix, '_events.csv'], 'w');",
            "fprintf(fid, 't [s],element,kind\\n');",
            "for r = 1:numel(events)",
            "  fprintf(fid, '%.17g,%s,%s\\n', events(r).t, events(r).element, events(r).kind);",
            "end",
            "fclose(fid);",
            "end",
        ]
        return lines

    def csv_header(self):
        """The trajectory CSV's header: ``t [s]``, each state and output with
        its unit (a name with a comma quoted)."""
        cols = ["t [s]"] + [f"{q.name} [{q.unit}]" if q.unit else q.name
                            for q in (*self.d.states, *self.d.outputs)]
        cols = [f'"{c}"' if "," in c else c for c in cols]
        return ",".join(cols).replace("'", "''")

    def contents(self):
        i, d = self.id, self.d
        lines = [f"% {d.name} -- exported by lineargraph {__version__}",
                 "%",
                 f"% Run it (MATLAB or Octave, in this folder):",
                 f"%   [t, x, y, events] = {i}_run(0.05);",
                 "%   plot(t, x); legend(" + ", ".join(f"'{q.name}'" for q in d.states) +
                 ", 'Interpreter', 'none')",
                 f"%   p = {i}_params(); p.{self.pr.of(d.parameters[0]) if d.parameters else 'R'}"
                 f" = 2 * p.{self.pr.of(d.parameters[0]) if d.parameters else 'R'};",
                 f"%   [t, x] = {i}_run(0.05, p);   % with a parameter changed",
                 "%",
                 "% Files",
                 f"%   {i}_params  - the parameters (struct), values in SI units",
                 f"%   {i}_x0      - the start values of the states",
                 f"%   {i}_inputs  - the inputs u(t)",
                 f"%   {i}_rhs     - the state equations dx/dt = f(t, x, u, p, mode)",
                 f"%   {i}_jac     - their Jacobian",
                 f"%   {i}_outputs - the outputs y = g(t, x, u, p, mode)",
                 f"%   {i}_events  - the stick/slip event guards",
                 f"%   {i}_settle  - the stick/slip mode logic",
                 f"%   {i}_run     - the driver (ode45/ode15s with the friction events)",
                 "%",
                 "% States"]
        lines += [f"%   x({k + 1}) {q.name} {_unit(q)}{q.description}"
                  for k, q in enumerate(d.states)]
        lines += ["%", "% Inputs"]
        lines += [f"%   u({k + 1}) {q.name} {_unit(q)}{q.description}"
                  for k, q in enumerate(d.inputs)] or ["%   (none)"]
        lines += ["%", "% Outputs"]
        lines += [f"%   y({k + 1}) {q.name}" for k, q in enumerate(d.outputs)] or ["%   (none)"]
        if d.friction:
            lines += ["%", "% Friction with exact stick-slip: " +
                      ", ".join(f.name for f in d.friction) + ".  In a mode where an element",
                      "% sticks, the states it holds (its velocity) keep the value they have in",
                      "% that mode (the comments of the rhs blocks say which).  The events: a",
                      "% sliding element stops when its velocity reaches zero; a stuck one",
                      "% breaks away when its constraint force reaches its static limit."]
        return lines


def _identifier(name):
    """The model's name as the files' prefix: lower case, at most 40 characters."""
    return _sanitize(str(name).lower())[:40].rstrip("_") or "model"


@checked_arguments
def to_matlab(model, folder, *, params=None, inputs=None, outputs=None, x0=None, overwrite=False):
    """Write a model as a folder of MATLAB/Octave functions.

    Parameters
    ----------
    model : System, controlled system or StateModel
        What to export (a model file's ``load_simulation`` result, say).
    folder : str or pathlib.Path
        The folder to write (created; its parent must exist).
    params : dict, optional
        Parameter values overriding the model's (the values written to
        ``<id>_params.m``).
    inputs : dict, optional
        Input name -> a number or an expression of ``t``.
    outputs : list of str, optional
        Output expressions (as in ``simulate``); the model's own outputs
        when not given.
    x0 : dict or sequence, optional
        Start values of the states (0 when not given).
    overwrite : bool
        Write into an existing folder (its files of this model are
        replaced); by default an existing ``folder`` is refused.

    Returns
    -------
    pathlib.Path
        The folder.  ``<id>`` is the model's name as a MATLAB name; the
        files are listed in this module's documentation and in the folder's
        ``Contents.m``.

    Raises
    ------
    ArgumentError
        ``folder`` exists (and not ``overwrite``), is a file, or its parent
        does not exist.
    ModelError
        Two names that are the same MATLAB name, an expression with a
        function MATLAB does not have, and what
        :func:`~lineargraph.export.hybrid.describe` refuses.
    ParameterError
        A parameter without a value, an unknown name in ``params``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import lineargraph as lg
    >>> s = lg.System("mass"); s.force_source("F", "v", value="sin(t)")
    >>> s.mass("m", "v", value=2.0); s.damper("b", "v", value=0.5)
    >>> out = to_matlab(s, pathlib.Path(tempfile.mkdtemp()) / "mass")
    >>> print((out / "mass_inputs.m").read_text().splitlines()[-2])
    u(1) = sin(t);  % F [N] input of through source 'F'
    >>> print((out / "mass_params.m").read_text().splitlines()[-3])
    p.b = 0.5;  % [N*s/m] parameter of damper 'b'
    """
    source_of(model, "to_matlab")  # a System, a controlled system or a StateModel
    expect(folder, (str, os.PathLike), to_matlab, "folder")
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise ArgumentError(f"to_matlab(): {str(folder)!r} exists and is not a folder")
    if folder.exists() and not overwrite:
        raise ArgumentError(f"to_matlab(): {str(folder)!r} exists; give overwrite=True (--force) "
                            "to write into it")
    if not folder.parent.is_dir():
        raise ArgumentError(f"to_matlab(): no directory {str(folder.parent)!r} to write "
                            f"{folder.name!r} in")
    d = describe(model, params=params, inputs=inputs, outputs=outputs, x0=x0)
    ident = _identifier(d.name)
    w = _Writer(d, ident)
    files = {f"{ident}_params.m": w.params(), f"{ident}_x0.m": w.x0(),
             f"{ident}_inputs.m": w.inputs(), f"{ident}_rhs.m": w.rhs(),
             f"{ident}_jac.m": w.jac(), f"{ident}_outputs.m": w.outputs(),
             f"{ident}_events.m": w.events(), f"{ident}_settle.m": w.settle(),
             f"{ident}_run.m": w.run(), "Contents.m": w.contents()}
    folder.mkdir(exist_ok=True)
    for name, lines in files.items():
        try:
            (folder / name).write_text("\n".join(lines) + "\n", encoding="utf-8")
        except OSError as exc:
            raise ArgumentError(f"to_matlab(): cannot write {str(folder / name)!r}: {exc}") from None
    return folder
