"""The numeric LTI model ``x' = A x + B u``, ``y = C x + D u``: one type for
the whole package.

:class:`LTI` is what the fast path :func:`~lineargraph.numeric.fastpath.numeric_state_space`
returns and what :meth:`LTI.from_model` makes of a linear
:class:`~lineargraph.StateModel` with numbers; every analysis function
(:mod:`lineargraph.analysis`), :func:`lineargraph.sim.linear.simulate_linear`
and :func:`lineargraph.simulate` take it.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a", value=1.0)
>>> s.resistor("R", "a", "b", 2.0); s.capacitor("C", "b", value=0.5)
>>> sys = LTI.from_model(s.state_model(outputs=["V_C"]))
>>> sys
<LTI 'RC': order 1, 1 input, 1 output (dense)>
>>> sys.A, sys.values["R"], sys.state_branches
(array([[-1.]]), 2.0, ('C',))
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping, Sequence
from dataclasses import KW_ONLY, dataclass, field, replace
from types import MappingProxyType
from typing import Any, Union

import numpy as np
import scipy.sparse as sps
import sympy as sp

from .._api import expect, Names, Params, checked_arguments, params_alias
from ..core.model import StateModel
from ..core.parameters import check_not_singular, resolve_parameters
from ..exceptions import AnalysisError, ModelError

__all__ = ["LTI", "parameter_values", "symbolic_matrices", "name_index"]

#: A matrix of an LTI: dense (numpy) or sparse (scipy.sparse).
Matrix = Union[np.ndarray, sps.spmatrix, sps.sparray]


def model_name(model):
    return getattr(model, "name", "model")


@checked_arguments
def name_index(names: Sequence[Any], which: Any, what: str, where: str,
               error: type[Exception] = AnalysisError) -> int:
    """Index of ``which`` (a name, a symbol or an int) in ``names``.

    Parameters
    ----------
    names : sequence of str or sympy.Symbol
        The names (states, inputs, outputs, parameters ...).
    which : str, sympy.Symbol or int
        A name or a position.
    what : str
        What a name is (``"input"``, ``"output"`` ...), for the message.
    where : str
        Whose names they are, for the message.
    error : type
        The exception class to raise (the caller's stage error).

    Returns
    -------
    int

    Raises
    ------
    AnalysisError
        Naming ``which`` and listing ``names`` when ``which`` is not one of
        them, or when an index is out of range.

    Examples
    --------
    >>> name_index(["V_C", "i_L"], "i_L", "state", "'RLC'")
    1
    >>> name_index(["V_C", "i_L"], "q", "state", "'RLC'")
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.AnalysisError: 'RLC' has no state 'q'; its states are V_C, i_L
    """
    names = [str(n) for n in names]
    if isinstance(which, numbers.Integral) and not isinstance(which, bool):
        if not 0 <= int(which) < len(names):
            raise error(f"{what} index {which} out of range for {where} ({len(names)} {what}s)")
        return int(which)
    if str(which) not in names:
        raise error(f"{where} has no {what} {str(which)!r}; its {what}s are "
                    f"{', '.join(names) or '(none)'}")
    return names.index(str(which))


def aslist(x):
    return list(x) if isinstance(x, (list, tuple)) else [x]


@checked_arguments
def parameter_values(model: Any, params: Params | None = None, *, allow_missing: bool = False,
                     values: Params | None = None) -> dict[sp.Symbol, float]:
    """The numeric value of every parameter of ``model``: its own
    ``values`` updated with ``params``.

    Parameters
    ----------
    model : StateModel
    params : dict, optional
        Values by name (or symbol) overriding the model's own.
    allow_missing : bool
        Leave out the parameters without a value instead of raising.
    values : dict, optional
        Deprecated alias of ``params``.

    Returns
    -------
    dict
        Parameter symbol to float, in the order of ``model.parameters``.

    Raises
    ------
    ParameterError
        When ``params`` names something
        that is not a parameter of the model, a parameter has no value
        (unless ``allow_missing``) or a value is not a finite number.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
    >>> s.capacitor("C", "b", value=1e-3)
    >>> parameter_values(s.state_model(), {"R": 5})
    {C: 0.001, R: 5.0}
    """
    expect(model, StateModel, parameter_values, "model")
    params = params_alias("parameter_values", params, values)
    syms = {p.name: p for p in model.parameters}
    vals = resolve_parameters(syms, model.values, params, where=f"model {model_name(model)!r}",
                              allow_missing=allow_missing, rules=getattr(model, "rules", None))
    return {syms[n]: v for n, v in vals.items()}


@checked_arguments
def symbolic_matrices(model: Any) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Matrix,
                                          tuple[str, ...]]:
    """``(A, B, C, D)`` of a linear StateModel as sympy matrices (``C = I``,
    ``D = 0`` when it has no outputs) and the output names.

    Parameters
    ----------
    model : StateModel
        A linear state model (its parameters stay symbols).

    Returns
    -------
    A, B, C, D : sympy.Matrix
        The state-space matrices.
    outputs : tuple of str
        The output names (the state names when the model has no outputs).

    Raises
    ------
    AnalysisError
        For a nonlinear model (linearize it first).

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
    >>> s.capacitor("C", "b")
    >>> symbolic_matrices(s.state_model())
    (Matrix([[-1/(C*R)]]), Matrix([[1/(C*R)]]), Matrix([[1]]), Matrix([[0]]), ('V_C',))
    """
    expect(model, StateModel, symbolic_matrices, "model")
    try:
        A, B = model.A, model.B
        if model.outputs:
            C, D = model.C, model.D
            outs = tuple(str(o) for o in model.outputs)
        else:
            C, D = sp.eye(model.order), sp.zeros(model.order, len(model.inputs))
            outs = tuple(str(x) for x in model.states)
    except ModelError as exc:
        raise AnalysisError(f"{exc}") from None
    return A, B, C, D, outs


def _matrix(M, shape, what, name):
    """``M`` as a float ndarray or a float CSR matrix of ``shape``."""
    if sps.issparse(M):
        M = sps.csr_matrix(M, dtype=float, copy=True)
    else:
        try:
            M = np.array(M, dtype=float)
        except (TypeError, ValueError):
            raise AnalysisError(f"LTI {name!r}: matrix {what} is not numeric") from None
        if M.size == 0:
            M = M.reshape(shape)
    if M.shape != shape:
        raise AnalysisError(f"LTI {name!r}: matrix {what} has shape {M.shape}, expected {shape} "
                            "(from the numbers of states, inputs and outputs)")
    if sps.issparse(M):
        if not np.all(np.isfinite(M.data)):
            raise AnalysisError(f"LTI {name!r}: matrix {what} has non-finite entries")
    elif not np.all(np.isfinite(M)):
        raise AnalysisError(f"LTI {name!r}: matrix {what} has non-finite entries")
    return M


def _plural(k, word):
    return f"{k} {word}" + ("" if k == 1 else "s")


@dataclass(frozen=True, eq=False, repr=False)
class LTI:
    """A numeric linear time-invariant model ``x' = A x + B u``,
    ``y = C x + D u`` (a frozen dataclass: its attributes cannot be
    rebound; :meth:`select` and :meth:`dense` give new ones).

    Attributes
    ----------
    A, B, C, D : numpy.ndarray or scipy.sparse.csr_matrix
        Float matrices (copies of those given).
    states, inputs, outputs : tuple of str
        Names, in the order of the symbolic model (``model.states`` etc.).
    state_branches : tuple of str
        The branch of each state (empty when not known).
    values : mapping
        The parameter values used (name to float; source inputs excluded,
        as in ``StateModel.values``).
    input_values : mapping
        Default input signals (name to number or expression of ``t``), as
        ``StateModel.input_values``; :func:`lineargraph.simulate` uses them.
    name : str

    Examples
    --------
    >>> import numpy as np
    >>> sys = LTI(-np.eye(1), np.ones((1, 1)), np.ones((1, 1)), np.zeros((1, 1)),
    ...           ("x",), ("u",), ("y",), name="lag")
    >>> sys.order, sys.is_sparse
    (1, False)
    """

    A: Matrix
    B: Matrix
    C: Matrix
    D: Matrix
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    _: KW_ONLY
    state_branches: tuple[str, ...] = ()
    values: Mapping[str, float] = field(default_factory=dict)
    input_values: Mapping[str, Any] = field(default_factory=dict)
    name: str = "LTI"

    def __post_init__(self):
        put = object.__setattr__
        name = str(self.name)
        put(self, "name", name)
        for f in ("states", "inputs", "outputs", "state_branches"):
            put(self, f, tuple(str(v) for v in getattr(self, f)))
        n, m, p = len(self.states), len(self.inputs), len(self.outputs)
        if self.state_branches and len(self.state_branches) != n:
            raise AnalysisError(f"LTI {name!r}: {len(self.state_branches)} state branches for "
                                f"{n} states")
        for what, shape in (("A", (n, n)), ("B", (n, m)), ("C", (p, n)), ("D", (p, m))):
            put(self, what, _matrix(getattr(self, what), shape, what, name))
        put(self, "values", MappingProxyType({str(k): float(v) for k, v in
                                              dict(self.values).items()}))
        put(self, "input_values", MappingProxyType({str(k): v for k, v in
                                                    dict(self.input_values).items()}))

    # ------------------------------------------------------------ views
    @property
    def order(self) -> int:
        """Number of states."""
        return len(self.states)

    @property
    def is_sparse(self) -> bool:
        """Whether the matrices are scipy.sparse."""
        return sps.issparse(self.A)

    @checked_arguments
    def dense(self) -> LTI:
        """The same model with dense numpy arrays (itself when dense).

        >>> from lineargraph.core.generators import rlc_ladder
        >>> from lineargraph.numeric import numeric_state_space
        >>> numeric_state_space(rlc_ladder(2), sparse=True).dense().A.shape
        (4, 4)
        """
        if not self.is_sparse:
            return self
        return replace(self, **{k: getattr(self, k).toarray() for k in "ABCD"})

    @checked_arguments
    def select(self, inputs: Names | str | None = None,
               outputs: Names | str | None = None) -> LTI:
        """The sub-system from ``inputs`` to ``outputs`` (names or indices;
        default all).

        Parameters
        ----------
        inputs : str, int or sequence of str or int, optional
            The inputs to keep, in the order given (default all).
        outputs : str, int or sequence of str or int, optional
            The outputs to keep, in the order given (default all).

        Returns
        -------
        LTI
            A new model with the selected columns of ``B`` and ``D``, rows
            of ``C`` and ``D``, and the default signals of the kept inputs.

        Raises
        ------
        AnalysisError
            For an unknown name or an index out of range.

        Examples
        --------
        >>> import numpy as np
        >>> sys = LTI(-np.eye(2), np.eye(2), np.eye(2), np.zeros((2, 2)), ("a", "b"),
        ...           ("u1", "u2"), ("y1", "y2"))
        >>> sys.select("u2", ["y1"]).B.tolist(), sys.select("u2", ["y1"]).outputs
        ([[0.0], [1.0]], ('y1',))
        """
        where = f"LTI {self.name!r}"
        ii = (list(range(len(self.inputs))) if inputs is None else
              [name_index(self.inputs, i, "input", where) for i in aslist(inputs)])
        oo = (list(range(len(self.outputs))) if outputs is None else
              [name_index(self.outputs, o, "output", where) for o in aslist(outputs)])
        D = self.D[oo][:, ii] if self.is_sparse else self.D[np.ix_(oo, ii)]
        return replace(self, B=self.B[:, ii], C=self.C[oo, :], D=D,
                       inputs=tuple(self.inputs[i] for i in ii),
                       outputs=tuple(self.outputs[o] for o in oo),
                       input_values={k: v for k, v in self.input_values.items()
                                     if k in {self.inputs[i] for i in ii}})

    def __repr__(self):
        kind = "sparse" if self.is_sparse else "dense"
        return (f"<LTI {self.name!r}: order {self.order}, {_plural(len(self.inputs), 'input')}, "
                f"{_plural(len(self.outputs), 'output')} ({kind})>")

    # ------------------------------------------------------- conversions
    @classmethod
    @checked_arguments
    def from_model(cls, model: StateModel, params: Params | None = None, *,
                   values: Params | None = None) -> LTI:
        """The numbers of a linear StateModel: ``A, B, C, D`` at the model's
        parameter values, ``params`` overriding them.

        A model without outputs gets its states as outputs (``C = I``).

        Parameters
        ----------
        model : StateModel
            Linear (use :func:`lineargraph.analysis.linearize` on a
            nonlinear one).
        params : dict, optional
            Parameter name to value.
        values : dict, optional
            Deprecated alias of ``params``.

        Raises
        ------
        ParameterError
            For an unknown parameter name or a parameter without a
            value (named).
        AnalysisError
            For a nonlinear model.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
        >>> s.capacitor("C", "b")
        >>> LTI.from_model(s.state_model(), {"C": 0.25}).A
        array([[-2.]])
        >>> LTI.from_model(s.state_model())
        Traceback (most recent call last):
        ...
        lineargraph.exceptions.ParameterError: model 'system': no value for parameter(s) C; set them on the system or pass params={...}
        """
        params = params_alias("LTI.from_model", params, values)
        A, B, C, D, outs = symbolic_matrices(model)
        pv = parameter_values(model, params)
        name = model_name(model)

        def num(M, what):
            check_not_singular(M, pv, rules=getattr(model, "rules", None),
                               where=f"model {name!r}")
            Mn = M.xreplace(pv)
            try:
                return np.array(Mn.tolist(), dtype=float).reshape(M.shape)
            except TypeError:
                free = sorted(map(str, Mn.free_symbols))
                raise AnalysisError(f"matrix {what} of {name!r} is not numeric: "
                                    f"no value for {', '.join(free)}") from None

        return cls(num(A, "A"), num(B, "B"), num(C, "C"), num(D, "D"),
                   tuple(str(x) for x in model.states), tuple(str(u) for u in model.inputs),
                   outs, state_branches=tuple(model.state_branches),
                   values={p.name: v for p, v in pv.items()},
                   input_values=dict(model.input_values), name=name)

    @checked_arguments
    def to_state_model(self) -> StateModel:
        """A :class:`~lineargraph.StateModel` of these numbers (no
        parameters, no tree): ``x' = A x + B u`` with the outputs ``C x + D u``
        as observed variables, for the generic simulator.

        >>> import numpy as np
        >>> sys = LTI(-np.eye(1), np.ones((1, 1)), 2 * np.ones((1, 1)), np.zeros((1, 1)),
        ...           ("x",), ("u",), ("y",))
        >>> m = sys.to_state_model()
        >>> m.equations, m.output_exprs
        ((Eq(dx/dt, u - x),), (2*x,))
        """
        xs = tuple(sp.Symbol(n) for n in self.states)
        us = tuple(sp.Symbol(n) for n in self.inputs)
        ys = tuple(sp.Symbol(n) for n in self.outputs)

        def rows(X, U):
            X, U = sps.csr_matrix(X), sps.csr_matrix(U)
            out = []
            for i in range(X.shape[0]):
                terms = []
                for M, syms in ((X, xs), (U, us)):
                    lo, hi = M.indptr[i], M.indptr[i + 1]
                    terms += [sympy_number(v) * syms[j]
                              for j, v in zip(M.indices[lo:hi], M.data[lo:hi])]
                out.append(sp.Add(*terms))
            return tuple(out)

        rhs = rows(self.A, self.B)
        gexprs = rows(self.C, self.D)
        observed = {y: g for y, g in zip(ys, gexprs) if y not in xs and y not in us}
        return StateModel(
            name=self.name, states=xs, state_branches=self.state_branches or self.states,
            inputs=us, parameters=(), rhs=rhs, outputs=ys, output_exprs=gexprs,
            observed=MappingProxyType(observed), values=MappingProxyType({}),
            input_values=MappingProxyType(dict(self.input_values)), tree=None, variables=None)


def sympy_number(v):
    v = float(v)
    return sp.Integer(int(v)) if v.is_integer() and abs(v) < 2**53 else sp.Float(v)
