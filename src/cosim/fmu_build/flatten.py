"""Modelica source -> explicit ODE, via pymoca (flattening) and a block-lower-triangular sort.

pymoca flattens a model into an implicit DAE, residuals r(der(x), x, z, u, p) = 0 in CasADi
expressions. The unknowns der(x) and z are matched to equations (maximum bipartite matching),
the equations ordered by the strongly connected components of their dependency graph (Tarjan),
and each block solved symbolically; a block must be linear in its own unknowns (it is then
solved with casadi.solve), which holds for every model in Modelica/.

The result is explicit: der(x) = f(x, u, p, t) and y = g(x, u, p, t).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import maximum_bipartite_matching

from ..errors import RunError

# pymoca 0.12 calls MX.__div__, which casadi 3.8 no longer defines
if not hasattr(ca.MX, "__div__"):
    ca.MX.__div__ = ca.MX.__truediv__


class ModelicaExportError(RunError):
    """The model cannot be turned into an explicit ODE (structurally singular, nonlinear block...)."""


@dataclass
class Variable:
    name: str
    symbol: ca.MX
    unit: str = ""
    description: str = ""
    start: float = 0.0


@dataclass
class Event:
    """A `when` clause: when `indicator` crosses zero upwards (`rising`) or downwards, each state of
    `reinit` takes its value (the FMU's event indicator and its transition)."""

    indicator: ca.MX
    rising: bool
    reinit: list[tuple[str, ca.MX]]


@dataclass
class ExplicitModel:
    """der(states) = ode(states, inputs, parameters, time); outputs = expressions of the same."""

    name: str
    description: str
    time: ca.MX
    states: list[Variable]
    inputs: list[Variable]
    parameters: list[Variable]
    outputs: list[Variable]
    ode: list[ca.MX]
    output_expressions: list[ca.MX]
    info: dict = field(default_factory=dict)
    events: list[Event] = field(default_factory=list)

    def function(self) -> ca.Function:
        """CasADi function (t, x, u, p) -> (xdot, y), for checks independent of the FMU."""
        x = ca.vertcat(*[v.symbol for v in self.states]) if self.states else ca.MX(0, 1)
        u = ca.vertcat(*[v.symbol for v in self.inputs]) if self.inputs else ca.MX(0, 1)
        p = ca.vertcat(*[v.symbol for v in self.parameters]) if self.parameters else ca.MX(0, 1)
        xdot = ca.vertcat(*self.ode) if self.ode else ca.MX(0, 1)
        y = ca.vertcat(*self.output_expressions) if self.output_expressions else ca.MX(0, 1)
        return ca.Function(self.name, [self.time, x, u, p], [xdot, y], ["t", "x", "u", "p"], ["xdot", "y"])


def read_package(folder: Path):
    """Parse every .mo file of a package folder (package.mo first) into one pymoca tree."""
    import pymoca.parser
    files = sorted(folder.glob("*.mo"), key=lambda f: (f.name != "package.mo", f.name))
    if not files:
        raise ModelicaExportError(f"{folder}: no Modelica files")
    tree = None
    for f in files:
        try:
            text = translate_events(f.read_text())
        except ModelicaExportError as exc:
            raise ModelicaExportError(f"{f}: {exc}") from None
        try:
            parsed = pymoca.parser.parse(text)
        except Exception as exc:
            raise ModelicaExportError(f"{f}: cannot parse: {exc}") from None
        if parsed is None:
            raise ModelicaExportError(f"{f}: cannot parse")
        if tree is None:
            tree = parsed
        else:
            tree.extend(parsed)
    return tree


_WHEN = re.compile(r"\bwhen\b(?P<body>.*?)\bend\s+when\s*;", re.S)
_BRANCH = re.compile(r"(?:^|\belsewhen\b)\s*(?P<condition>.*?)\s*\bthen\b\s*(?P<actions>.*?)(?=\belsewhen\b|$)", re.S)
_REINIT = re.compile(r"reinit\s*\(\s*(?P<state>[A-Za-z_]\w*)\s*,\s*(?P<value>[^;]*?)\)\s*;", re.S)
_RELATION = re.compile(r"^(?P<lhs>[^<>=]+?)\s*(?P<op><=|>=|<|>)\s*(?P<rhs>[^<>=]+)$", re.S)
#: names of the equations `translate_events` adds (their solutions are the events' expressions)
_INDICATOR = re.compile(r"^(?P<scope>.*?)__event(?P<k>\d+)_(?P<direction>up|down)_z$")
_VALUE = re.compile(r"^(?P<scope>.*?)__event(?P<k>\d+)_(?P<j>\d+)_reinit__(?P<state>\w+)$")


_IF = re.compile(r"\b(?:else)?if\b(?P<condition>.*?)\bthen\b", re.S)
_NO_EVENT = re.compile(r"\bnoEvent\s*\(")


def _masked(text: str) -> str:
    """`text` with the insides of string literals and comments blanked (same length), so that the words
    of a documentation string are never read as Modelica."""
    out, i, n = list(text), 0, len(text)
    while i < n:
        if text.startswith("//", i) or text.startswith("/*", i):
            end = text.find("\n" if text[i + 1] == "/" else "*/", i + 2)
            end = n if end < 0 else end + (0 if text[i + 1] == "/" else 2)
            out[i:end] = " " * (end - i)
            i = end
        elif text[i] == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out[i + 1:min(j, n)] = " " * (min(j, n) - i - 1)
            i = j + 1
        else:
            i += 1
    return "".join(out)


def _without_no_event(condition: str) -> str:
    """A condition with every noEvent(...) part removed (its relations generate no event, as in Modelica)."""
    while (m := _NO_EVENT.search(condition)) is not None:
        depth, j = 1, m.end()
        while j < len(condition) and depth:
            depth += {"(": 1, ")": -1}.get(condition[j], 0)
            j += 1
        condition = condition[:m.start()] + " true " + condition[j:]
    return condition


def translate_events(text: str) -> str:
    """Rewrite a Modelica class's events into equations pymoca 0.12 can sort (its CasADi backend generates
    neither `when` equations nor `noEvent`), for `flatten` to turn back into `Event`s and the exporter into
    FMI event indicators:

    * each branch `when a > b then reinit(x, e); ...` (or `elsewhen`, or `<`) becomes an algebraic
      variable __event<k>_up_z = a - b (down for `<`) and one per reinit, __event<k>_<j>_reinit__x = e
      (`pre(x)` read as x, its value just before the event); a branch must be one relation and reinit
      states of its own class, anything else is refused, named;
    * each relation in the condition of an `if` (expression or equation, and `elseif`) becomes an
      indicator without a transition, __event<k>_up_z = a - b, so that an importer stops at the switch,
      as Modelica's relations generate events; relations inside `noEvent(...)` do not (and `noEvent` is
      dropped for pymoca), conditions that are not relations (a Boolean parameter) need none.

    Strings and comments are never read. A class without events is returned unchanged."""
    masked = _masked(text)
    declarations, equations, count = [], [], [0]

    def indicator(relation: re.Match, direction: str) -> int:
        k = count[0]
        count[0] += 1
        declarations.append(f"  Real __event{k}_{direction}_z;")
        equations.append(f"  __event{k}_{direction}_z = ({relation['lhs'].strip()}) - ({relation['rhs'].strip()});")
        return k

    pieces, position = [], 0
    for match in _WHEN.finditer(masked):
        body = text[match.start("body"):match.end("body")]
        for branch in _BRANCH.finditer(body):
            condition, actions = " ".join(branch["condition"].split()), branch["actions"]
            relation = _RELATION.match(condition)
            if relation is None:
                raise ModelicaExportError(f"when {condition!r}: the exporter handles one relation (a < b, a > b)")
            k = indicator(relation, "up" if relation["op"] in (">", ">=") else "down")
            reinits = list(_REINIT.finditer(actions))
            if not reinits or _REINIT.sub("", actions).strip():
                raise ModelicaExportError(f"when {condition!r}: the exporter handles reinit(state, value); only")
            for j, r in enumerate(reinits):
                value = re.sub(r"\bpre\s*\(\s*([A-Za-z_]\w*)\s*\)", r"\1", r["value"])
                declarations.append(f"  Real __event{k}_{j}_reinit__{r['state']};")
                equations.append(f"  __event{k}_{j}_reinit__{r['state']} = {value};")
        pieces.append(text[position:match.start()])
        position = match.end()
    pieces.append(text[position:])
    rewritten = "".join(pieces)
    masked = _masked(rewritten)
    for match in _IF.finditer(masked):
        condition = _without_no_event(" ".join(rewritten[match.start("condition"):match.end("condition")].split()))
        for part in re.split(r"\b(?:and|or|not)\b", condition):
            relation = _RELATION.match(part.strip().strip("()").strip())
            if relation is not None:
                indicator(relation, "up")
    # pymoca does not know noEvent: keep its argument (in parentheses), outside strings and comments
    spans = [m.span() for m in _NO_EVENT.finditer(masked)]
    for start, end in reversed(spans):
        rewritten = rewritten[:start] + "(" + rewritten[end:]
    if not count[0]:
        return rewritten
    masked = _masked(rewritten)
    header = re.search(r"\b(?:model|block|class)\s+\w+[^\n]*\n", masked)
    section = re.search(r"^\s*equation\b", masked, re.M)
    if header is None or section is None:
        raise ModelicaExportError("an event outside a model's equation section")
    # the variables right after the class header, their equations first in its equation section
    return (rewritten[:header.end()] + "\n".join(declarations) + "\n" + rewritten[header.end():section.end()]
            + "\n" + "\n".join(equations) + rewritten[section.end():])


def _events(by_name: dict[str, ca.MX]) -> list[Event]:
    """The `Event`s of the equations `translate_events` added, from their solved expressions."""
    events: dict[tuple[str, int], Event] = {}
    for name, expression in by_name.items():
        m = _INDICATOR.match(name)
        if m:
            events[(m["scope"], int(m["k"]))] = Event(expression, m["direction"] == "up", [])
    for name, expression in sorted(by_name.items()):
        m = _VALUE.match(name)
        if m:
            events[(m["scope"], int(m["k"]))].reinit.append((m["scope"] + m["state"], expression))
    return [events[key] for key in sorted(events)]


def _tarjan(n: int, edges: list[list[int]]) -> list[list[int]]:
    """Strongly connected components; each is emitted after every component it depends on."""
    index, low, on_stack, stack, order, counter = [-1] * n, [0] * n, [False] * n, [], [], [0]

    def visit(v: int) -> None:
        work = [(v, iter(edges[v]))]
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack[v] = True
        while work:
            node, it = work[-1]
            advanced = False
            for w in it:
                if index[w] == -1:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append((w, iter(edges[w])))
                    advanced = True
                    break
                if on_stack[w]:
                    low[node] = min(low[node], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    w = stack.pop()
                    on_stack[w] = False
                    component.append(w)
                    if w == node:
                        break
                order.append(component)

    for v in range(n):
        if index[v] == -1:
            visit(v)
    return order


def flatten(tree, model_name: str) -> ExplicitModel:
    """Flatten `model_name` (e.g. 'Cosim.CompressorStage') into an explicit ODE."""
    import pymoca.backends.casadi.generator as gen
    try:
        model = gen.generate(tree, model_name, {"detect_aliases": False})
    except Exception as exc:
        raise ModelicaExportError(f"{model_name}: pymoca could not flatten the model: {exc}") from None

    states = [Variable(s.symbol.name(), s.symbol, s.unit or "", "", float(s.start if s.start is not None else 0.0))
              for s in model.states]
    der = [s.symbol for s in model.der_states]
    algebraic = [s.symbol for s in model.alg_states]
    unknowns = der + algebraic
    equations = [e for e in model.equations]
    if len(equations) != len(unknowns):
        raise ModelicaExportError(f"{model_name}: {len(equations)} equations for {len(unknowns)} unknowns")
    n = len(unknowns)
    incidence = np.zeros((n, n), dtype=bool)
    for i, eq in enumerate(equations):
        for j, u in enumerate(unknowns):
            incidence[i, j] = ca.depends_on(eq, u)
    match = maximum_bipartite_matching(csr_matrix(incidence.astype(int)), perm_type="column")
    if np.any(match < 0):
        unmatched = [equations[i] for i in np.flatnonzero(match < 0)]
        raise ModelicaExportError(f"{model_name}: structurally singular near {unmatched[:3]}")
    owner = {int(match[i]): i for i in range(n)}  # unknown index -> equation index
    edges = [[owner[j] for j in np.flatnonzero(incidence[i]) if owner[j] != i] for i in range(n)]
    blocks = _tarjan(n, edges)

    solved: dict[int, ca.MX] = {}
    for block in blocks:
        cols = [int(match[i]) for i in block]
        z = ca.vertcat(*[unknowns[j] for j in cols])
        known = [(unknowns[j], solved[j]) for j in solved]
        residual = ca.vertcat(*[equations[i] for i in block])
        if known:
            residual = ca.substitute([residual], [k for k, _ in known], [v for _, v in known])[0]
        jac = ca.jacobian(residual, z)
        if ca.depends_on(jac, z):
            names = [unknowns[j].name() for j in cols]
            raise ModelicaExportError(f"{model_name}: the block solving {names} is nonlinear in its unknowns")
        r0 = ca.substitute(residual, z, ca.DM.zeros(z.shape))
        solution = ca.solve(jac, -r0) if len(cols) > 1 else -r0 / jac
        for k, j in enumerate(cols):
            solved[j] = solution[k]

    ode = [solved[j] for j in range(len(der))]
    by_name = {u.name(): solved[j] for j, u in enumerate(unknowns)}
    by_name.update({s.name: s.symbol for s in states})
    meta = {s.symbol.name(): s for s in list(model.states) + list(model.alg_states)}
    outputs = []
    for name in model.outputs:
        s = meta[name]
        outputs.append(Variable(name, s.symbol, s.unit or "", "", 0.0))
    inputs = [Variable(s.symbol.name(), s.symbol, s.unit or "", "", float(s.value if isinstance(s.value, (int, float)) else 0.0))
              for s in model.inputs]
    # independent parameters (numeric values) become FMU parameters; parameters bound to others
    # (sub-component modifiers such as cyl.R = R) are substituted out
    parameters, dependent = [], []
    by_symbol_name = {s.symbol.name(): s.symbol for s in model.parameters}
    for s in model.parameters:
        value = s.value
        if isinstance(value, ca.MX) and value.is_symbolic() and ca.is_equal(value, s.symbol):
            # pymoca 0.12 resolves the modifier cyl(R=R) in the component's own scope, giving
            # cyl.R = cyl.R; Modelica evaluates it in the enclosing scope, so bind it to R there
            name = s.symbol.name()
            scope, _, leaf = name.rpartition(".")
            parent = scope.rpartition(".")[0]
            target = f"{parent}.{leaf}" if parent else leaf
            if target not in by_symbol_name:
                raise ModelicaExportError(f"{model_name}: modifier of {name} refers to a missing {target}")
            value = by_symbol_name[target]
        if isinstance(value, (ca.MX, ca.SX)) and not value.is_constant():
            dependent.append((s.symbol, value))
            continue
        try:
            value = float(ca.evalf(value)) if isinstance(value, (ca.MX, ca.SX)) else float(value)
        except Exception:
            raise ModelicaExportError(f"{model_name}: parameter {s.symbol.name()} needs a value") from None
        parameters.append(Variable(s.symbol.name(), s.symbol, s.unit or "", "", value))
    events = _events(by_name)
    event_expressions = [e for ev in events for e in [ev.indicator] + [v for _, v in ev.reinit]]
    expressions = ode + [by_name[o.name] for o in outputs] + event_expressions
    for _ in range(len(dependent)):
        if not dependent:
            break
        expressions = ca.substitute(expressions, [d for d, _ in dependent], [v for _, v in dependent])
    resolved = iter(expressions[len(ode) + len(outputs):])
    for ev in events:
        ev.indicator = next(resolved)
        ev.reinit = [(state, next(resolved)) for state, _ in ev.reinit]
    expressions = expressions[:len(ode) + len(outputs)]
    leftover = [d.name() for d, _ in dependent if any(ca.depends_on(e, d) for e in expressions)]
    if leftover:
        raise ModelicaExportError(f"{model_name}: parameters {leftover} could not be resolved")
    described = ExplicitModel(model_name.split(".")[-1], "", model.time, states, inputs, parameters, outputs,
                              expressions[:len(ode)], expressions[len(ode):], {"blocks": len(blocks), "equations": n},
                              events)
    _describe(tree, model_name, described)
    return described


def _describe(tree, model_name: str, model: ExplicitModel) -> None:
    """Copy the Modelica description strings of the model and its variables."""
    import pymoca.ast as ast
    import pymoca.tree as ptree
    flat = ptree.flatten(tree, ast.ComponentRef.from_string(model_name))
    cls = flat.classes[model_name]
    comments = {name: (sym.comment or "") for name, sym in cls.symbols.items()}
    model.description = (cls.comment or "").strip()
    for v in model.states + model.inputs + model.parameters + model.outputs:
        v.description = comments.get(v.name, "").strip()
