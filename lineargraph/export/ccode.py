"""C source of a model description (:mod:`lineargraph.export.hybrid`).

:func:`model_c` writes the per-model part of an FMU's C code: the start
values, and for every stick/slip mode one C function each for the
derivatives, their Jacobian (:meth:`~lineargraph.export.hybrid.Mode.jacobian`),
the outputs, the event guards, the held states and the constraint forces,
printed by sympy's C99 printer after common-subexpression elimination, plus
the input signals of time.  The generic FMI 2.0 runtime that calls them
(the mode logic of :meth:`~lineargraph.export.hybrid.ModelDescription.settle`,
the events, the Co-Simulation integrator) is the package data file
``lineargraph/export/fmi2/lg_fmi2.c``, the same for every model.

The arrays the functions read
-----------------------------
``x`` the states, ``u`` the inputs and ``p`` the parameters in the
description's order, ``dir`` the sliding direction (+1 or -1) of each
friction element (in :attr:`ModelDescription.friction` order, which is by
name), ``t`` time.

Guards
------
Two per friction element (``g[2*i]``, ``g[2*i+1]``), each
:attr:`~lineargraph.export.hybrid.Event.guard` (positive while the mode
holds): a stuck element's ``break+`` and ``break-`` guards; a sliding
element's ``stop`` guard (``dir * velocity``: the guard of the description's
stop event for either direction) and the constant 1 as padding.
"""

import re

import sympy as sp
from sympy.printing.c import C99CodePrinter

from ..core.classification import t as T_SYMBOL
from ..exceptions import ModelError

__all__ = ["c_expression", "model_c", "c_identifier"]

_NOT_SUPPORTED = "Not supported in C"


def c_identifier(name):
    """A valid C identifier made of ``name`` (the FMU's modelIdentifier).

    >>> c_identifier("Eversion robot (complete system)")
    'Eversion_robot_complete_system'
    >>> c_identifier("2 tanks")
    'm_2_tanks'
    """
    s = re.sub(r"[^0-9A-Za-z_]+", "_", str(name)).strip("_")
    s = re.sub(r"_+", "_", s) or "model"
    return f"m_{s}" if s[0].isdigit() else s


class _Printer(C99CodePrinter):
    """C99, relations in parentheses."""

    def _print_Relational(self, expr):
        return f"({self._print(expr.lhs)} {expr.rel_op} {self._print(expr.rhs)})"


def c_expression(expr, names, where):
    """One expression in C.

    Parameters
    ----------
    expr : sympy.Expr
    names : dict
        Symbol -> its C text (``x[0]``, ``p[3]``); every free symbol of
        ``expr`` must be in it.
    where : str
        Named in the error (the element or quantity, the mode).

    Raises
    ------
    ModelError
        A symbol that is not in ``names``, or a function the C printer cannot
        express, naming the expression and ``where``.

    Examples
    --------
    >>> x, y = sp.symbols("x y")
    >>> c_expression(sp.Max(x, 0) + sp.sign(y) * sp.exp(-x**2), {x: "x[0]", y: "x[1]"}, "e")
    'fmax(0, x[0]) + exp(-pow(x[0], 2))*(((x[1]) > 0) - ((x[1]) < 0))'
    >>> c_expression(sp.besselj(0, x), {x: "x[0]"}, "law of 'R'")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ModelError: law of 'R': the C printer cannot express besselj(0, x) (besselj has no C equivalent)
    """
    expr = sp.sympify(expr)
    unknown = expr.free_symbols - set(names)
    if unknown:
        raise ModelError(f"{where}: {expr} uses {', '.join(sorted(map(str, unknown)))}, which "
                         "is no state, input, parameter or friction direction of the model")
    sub = {s: sp.Symbol(names[s]) for s in expr.free_symbols}
    printer = _Printer({"strict": False})
    try:
        text = printer.doprint(expr.xreplace(sub))
    except (ValueError, TypeError, NotImplementedError) as exc:
        raise ModelError(f"{where}: the C printer cannot express {expr} ({exc})") from None
    if _NOT_SUPPORTED in text:
        funcs = sorted(set(re.findall(r"/\* (\w+) \*/", text)))
        raise ModelError(f"{where}: the C printer cannot express {expr} "
                         f"({', '.join(funcs) or 'a function'} has no C equivalent)")
    return " ".join(line.strip() for line in text.splitlines())


def _block(exprs, targets, names, where):
    """C statements assigning ``exprs`` to ``targets``, after cse (``where``:
    one text per expression, naming it in an error)."""
    exprs = [sp.sympify(e) for e in exprs]
    if not exprs:
        return ["    (void)t; (void)x; (void)u; (void)p; (void)dir;"]
    for e, w in zip(exprs, where):  # an unprintable expression is named as written
        c_expression(e, names, w)
    reps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("c_"), optimizations=None)
    where = ", ".join(dict.fromkeys(where))
    local = dict(names)
    lines = ["    (void)t; (void)x; (void)u; (void)p; (void)dir;"]
    for s, e in reps:
        lines.append(f"    const double {s} = {c_expression(e, local, where)};")
        local[s] = str(s)
    for tgt, e in zip(targets, reduced):
        lines.append(f"    {tgt} = {c_expression(e, local, where)};")
    return lines


def _c_double(v):
    v = float(v)
    return repr(v) if v == v else "NAN"


def _c_string(s):
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"').replace("\n", " ") + '"'


def _names(desc):
    names = {T_SYMBOL: "t"}
    names.update({q.symbol: f"x[{i}]" for i, q in enumerate(desc.states)})
    names.update({q.symbol: f"u[{i}]" for i, q in enumerate(desc.inputs)})
    names.update({q.symbol: f"p[{i}]" for i, q in enumerate(desc.parameters)})
    names.update({f.direction: f"dir[{i}]" for i, f in enumerate(desc.friction)})
    return names


def model_c(desc):
    """The per-model C header (``lg_model.h``) of a description.

    Parameters
    ----------
    desc : ModelDescription

    Returns
    -------
    str

    Raises
    ------
    ModelError
        An expression the C printer cannot express, naming it and the
        quantity (state, output, friction element) and the mode.

    Examples
    --------
    >>> import lineargraph as lg
    >>> from lineargraph.export.hybrid import describe
    >>> s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
    >>> s.resistor("R", "a", "b", 1e3); s.capacitor("C", "b", value=1e-6)
    >>> code = model_c(describe(s))
    >>> print(code[code.index("static void lg_derivatives_0"):].split("}")[0])
    static void lg_derivatives_0(double t, const double *x, const double *u, const double *p, const double *dir, double *out) {
        (void)t; (void)x; (void)u; (void)p; (void)dir;
        const double c_0 = 1.0/p[0];
        const double c_1 = 1.0/p[1];
        out[0] = c_0*c_1*u[0] - c_0*c_1*x[0];
        (void)out;
    <BLANKLINE>
    """
    names = _names(desc)
    nx, nu, ny, np_, nf = (len(desc.states), len(desc.inputs), len(desc.outputs),
                           len(desc.parameters), len(desc.friction))
    nmodes = 1 << nf
    xs = [q.symbol for q in desc.states]
    pidx = {q.symbol: i for i, q in enumerate(desc.parameters)}
    out = ["/* Generated by lineargraph from the model " + _c_string(desc.name)[1:-1]
           + ": do not edit. */",
           f"#define LG_NX {nx}", f"#define LG_NU {nu}", f"#define LG_NY {ny}",
           f"#define LG_NP {np_}", f"#define LG_NF {nf}", f"#define LG_NMODES {nmodes}",
           f"#define LG_MODEL_NAME {_c_string(desc.name)}", ""]
    for arr_name, qs in (("x", desc.states), ("u", desc.inputs), ("p", desc.parameters)):
        for i, q in enumerate(qs):
            text = f"{q.name}{' [' + q.unit + ']' if q.unit else ''}: {q.description}"
            out.append(f"/* {arr_name}[{i}] {text.replace('*/', '* /')} */")
    for i, f in enumerate(desc.friction):
        out.append(f"/* dir[{i}] sliding direction of friction element {f.name!r} */")
    out.append("")

    def arr(name, vals, ctype="double", fmt=_c_double):
        vals = list(vals) or [0]
        return f"static const {ctype} {name}[{len(vals)}] = {{{', '.join(map(fmt, vals))}}};"

    out.append(arr("LG_X0", [q.value for q in desc.states]))
    out.append(arr("LG_U0", [q.value if q.signal is None else 0.0 for q in desc.inputs]))
    out.append(arr("LG_U_IS_SIGNAL", [int(q.signal is not None) for q in desc.inputs], "int",
                   str))
    out.append(arr("LG_P0", [q.value for q in desc.parameters]))
    out.append(arr("LG_STATIC", [pidx[f.static] for f in desc.friction], "int", str))
    out.append("static const char *LG_FRICTION_NAMES[%d] = {%s};" % (
        max(nf, 1), ", ".join(_c_string(f.name) for f in desc.friction) or "0"))
    avail, why = [], []
    for k in range(nmodes):
        stuck = frozenset(f.name for i, f in enumerate(desc.friction) if k >> i & 1)
        m = desc.modes.get(stuck)
        avail.append(int(m is not None))
        why.append(_c_string(desc.unavailable.get(stuck, "")) if m is None else '""')
    out.append(arr("LG_MODE_AVAILABLE", avail, "int", str))
    out.append(f"static const char *LG_MODE_UNAVAILABLE[{nmodes}] = {{{', '.join(why)}}};")
    out.append("")
    sig = "(double t, const double *x, const double *u, const double *p, const double *dir, " \
          "double *out)"

    # the input signals of time
    body = []
    for i, q in enumerate(desc.inputs):
        if q.signal is not None:
            where = f"signal of input {q.name!r}"
            body.append(f"    u[{i}] = {c_expression(q.signal, names, where)};")
    out += ["static void lg_signals(double t, const double *p, double *u) {",
            "    (void)t; (void)p; (void)u;", *body, "}", ""]

    funcs = {"derivatives": [], "jacobian": [], "outputs": [], "guards": [], "held": [],
             "forces": [], "velocities": []}
    for k in range(nmodes):
        stuck = frozenset(f.name for i, f in enumerate(desc.friction) if k >> i & 1)
        m = desc.modes.get(stuck)
        if m is None:
            for fn in funcs.values():
                fn.append(None)
            continue
        mname = f"the mode with {sorted(stuck)} stuck" if nf else "the model"
        parts = {
            "derivatives": (m.derivatives, [f"out[{i}]" for i in range(nx)],
                            [f"{mname}, d{q.name}/dt" for q in desc.states]),
            "outputs": (m.outputs, [f"out[{i}]" for i in range(ny)],
                        [f"{mname}, output {q.name}" for q in desc.outputs])}
        J = m.jacobian(xs) if nx else sp.zeros(0, 0)
        parts["jacobian"] = ([J[i, j] for i in range(nx) for j in range(nx)],
                             [f"out[{i * nx + j}]" for i in range(nx) for j in range(nx)],
                             [f"{mname}, Jacobian of d{q.name}/dt" for q in desc.states
                              for _ in range(nx)])
        g, gt, forces, ft, vel, vt, gw, fw, vw = [], [], [], [], [], [], [], [], []
        plus = {f.name: 1 for f in desc.friction}
        evs = {(e.element, e.kind): e for e in desc.events(stuck, plus)}
        for i, f in enumerate(desc.friction):
            if f.name in stuck:
                g += [evs[f.name, "break+"].guard, evs[f.name, "break-"].guard]
                forces.append(m.force[f.name])
                ft.append(f"out[{i}]")
                gw += [f"{mname}, break-away guards of friction element {f.name!r}"] * 2
                fw.append(f"{mname}, constraint force of friction element {f.name!r}")
            else:
                # the stop guard for dir = +1 is the velocity; for either direction dir*velocity
                g += [f.direction * evs[f.name, "stop"].guard, sp.Integer(1)]
                vel.append(m.velocity[f.name])
                vt.append(f"out[{i}]")
                gw += [f"{mname}, stop guard of friction element {f.name!r}"] * 2
                vw.append(f"{mname}, velocity of friction element {f.name!r}")
            gt += [f"out[{2 * i}]", f"out[{2 * i + 1}]"]
        parts["guards"] = (g, gt, gw)
        parts["forces"] = (forces, ft, fw)
        parts["velocities"] = (vel, vt, vw)
        held = list(m.held.items())
        hidx = {s: i for i, s in enumerate(xs)}
        parts["held"] = ([e for _, e in held], [f"out[{hidx[s]}]" for s, _ in held],
                         [f"{mname}, held value of {s}" for s, _ in held])
        for what, (exprs, targets, where) in parts.items():
            fname = f"lg_{what}_{k}"
            out += [f"static void {fname}{sig} {{", *_block(exprs, targets, names, where),
                    "    (void)out;", "}", ""]
            funcs[what].append(fname)
    for what, fl in funcs.items():
        out.append(f"typedef void (*lg_{what}_fn){sig};")
        out.append(f"static const lg_{what}_fn LG_{what.upper()}[{nmodes}] = "
                   f"{{{', '.join(f or '0' for f in fl)}}};")
    return "\n".join(out) + "\n"
