"""Compare eomgen with the nodal oracle on one network; every comparison is a case.

For a network the cases are: whether it is accepted (the oracle expects a
refusal only for a loop that locks a node, prescribed motions that conflict,
or a part held by nothing); for every (input, output) pair the transfer
function and the state-space realization :math:`C(sI-A)^{-1}B + D` at several
random complex frequencies; the characteristic polynomial up to a constant; the
order; and, under gravity, every output's static value.

A disagreement is put in a *defect class*; the classes named in
:data:`KNOWN` are the engine defects of issue 9, every other disagreement is
``"unexplained"``.

Examples
--------
>>> from networks import issue_networks
>>> cases = run_network(issue_networks()[0])
>>> {c.route for c in cases} >= {"acceptance", "transfer"}
True
"""

from __future__ import annotations

import random
import traceback
from dataclasses import dataclass, field

import numpy as np
from bridge import Engine
from networks import features
from nodal import Network, analyse, order, relative_growth, solve, static

import eomgen as eg

__all__ = ["FOUND", "KNOWN", "Case", "classify", "run_network", "tally"]

RTOL = 1e-7
ATOL = 1e-9

#: Defect classes of issue 9 (a disagreement in one of them is a known engine defect).
KNOWN = {
    "ss-velocity-source": "state-space outputs are wrong when a velocity source is present",
    "velocity-node-dampers": "a velocity-driven node touched only by dampers loses its position",
    "loop-refused": "a valid loop (a pulley in it, or prescribed nodes) is refused depending on declaration order",
    "ss-refused": "state_space refuses a network whose transfer functions are proper",
}

#: Defect classes the oracle found beyond those the issue lists.
FOUND = {
    "lock-accepted": "a loop that locks (floating transformers hold a node at rest) or conflicting motions are accepted",
    "tf-refused": "an output needing one input's second derivative is refused for every input",
    "timeout": "more than the time limit on one small network (square-root parameters: the EX-domain cancel in transfer; "
    "symbolic bars coupling a few coordinates: the cancel after LUsolve in state_space's descriptor reduction)",
}


@dataclass
class Case:
    """One comparison. ``status`` is "agree", "refused-both" or "disagree"."""

    network: str
    route: str
    input: str = ""
    output: str = ""
    status: str = "agree"
    defect: str = ""
    detail: str = ""
    features: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.status != "disagree"


def frequencies(net: Network, n: int = 5) -> np.ndarray:
    """Random complex frequencies (off the axes, |s| in [0.4, 2.5]) seeded by the network."""
    rng = random.Random(f"s:{net.label}:{len(net.parts)}")
    return np.array(
        [rng.uniform(0.4, 2.5) * np.exp(1j * rng.uniform(0.15, np.pi - 0.15)) for _ in range(n)]
    )


def _close(a: np.ndarray, b: np.ndarray) -> bool:
    a, b = np.asarray(a, dtype=complex), np.asarray(b, dtype=complex)
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return False
    return bool(np.all(np.abs(a - b) <= RTOL * np.maximum(np.abs(a), np.abs(b)) + ATOL))


def classify(route: str, feats: list[str], refused: str = "", detail: str = "") -> str:
    """The defect class of a disagreement on ``route`` for a network with ``feats``."""
    if route == "acceptance" and detail.startswith("locking loop accepted"):
        return "lock-accepted"
    if refused:
        if route == "acceptance" and refused == "KinematicsError":
            return "loop-refused"
        if "second derivative of input" in detail:
            return "tf-refused"  # the output itself is refused, whatever the route
        if route == "state space":
            return "ss-refused"
        return "unexplained"
    if route == "state space" and "velocity" in feats:
        return "ss-velocity-source"
    if (
        route in ("transfer", "state space", "static")
        and "velocity node held by dampers only" in feats
    ):
        return "velocity-node-dampers"
    return "unexplained"


def _show(v: np.ndarray) -> str:
    return "[" + ", ".join(f"{complex(z):.6g}" for z in np.asarray(v)[:2]) + ", ...]"


def run_network(
    net: Network, n_s: int = 5, numbers: bool = False, radicals: bool = False
) -> list[Case]:
    """Run every comparison on ``net`` and return the cases.

    ``numbers``: give eomgen the parameter values as exact rationals instead of
    symbols (faster; the symbolic route is the default); ``radicals``: give
    the transformers' radii and arms as square roots of symbols.
    """
    feats = features(net)
    label = net.label
    cases: list[Case] = []

    def case(route, status="agree", u="", y="", detail="", refused=""):
        defect = classify(route, feats, refused, detail) if status == "disagree" else ""
        cases.append(Case(label, route, u, y, status, defect, detail, feats))

    svals = frequencies(net, n_s)
    an = analyse(net)
    sol = solve(net, svals)
    locked = bool(an.locked) or an.conflict
    try:
        eng = Engine(net, numbers, radicals)
    except eg.EomgenError as exc:
        kind = type(exc).__name__
        if locked or sol.singular:
            case("acceptance", "refused-both", detail=f"{kind}: {exc}")
        else:
            case("acceptance", "disagree", detail=f"{kind}: {exc}", refused=kind)
        return cases
    if locked:
        what = f"locked: {an.locked}" if an.locked else "prescribed motions conflict"
        case("acceptance", "disagree", detail=f"locking loop accepted ({what})")
    elif not sol.singular:
        case("acceptance")
    specs = [y.spec for y in net.outputs]
    inputs = list(net.inputs)
    if sol.singular:
        for u in inputs:
            for y in specs:
                try:
                    eng.transfer(u, y)(svals)
                except eg.EomgenError:
                    case("transfer", "refused-both", u, y)
                else:
                    case("transfer", "disagree", u, y, "a singular network was answered")
        return cases
    # -- transfer functions -------------------------------------------------
    growth = relative_growth(net)
    refused_outputs: set[str] = set()
    for u in inputs:
        for y in specs:
            expect = sol.response[u, y]
            try:
                got = eng.transfer(u, y)(svals)
            except eg.EomgenError as exc:
                refused_outputs.add(y)
                if growth[u, y] > 0:
                    case("transfer", "refused-both", u, y, f"improper: {exc}")
                else:
                    case("transfer", "disagree", u, y, str(exc), refused=type(exc).__name__)
                continue
            if _close(got, expect):
                case("transfer", "agree", u, y)
            else:
                case("transfer", "disagree", u, y, f"expected {_show(expect)} got {_show(got)}")
    # -- state space: one realization for every output proper for every input
    proper = [y for y in specs if all(growth[u, y] <= 0 for u in inputs)]
    _state_space(eng, sol, svals, proper, inputs, case)
    o_orc = order(net)
    if proper and getattr(eng, "n_states", None) is not None:
        # docs/engine.md: the number of states is the system's order plus at most one
        # integrator per velocity source (its driven position)
        n, lo = eng.n_states, o_orc
        hi = o_orc + len(net.of_kind("velocity"))
        ok = lo <= n <= hi
        case(
            "states",
            "agree" if ok else "disagree",
            detail=f"{n} states, order {o_orc}, at most {hi}",
        )
    for y in specs:
        if y in proper:
            continue
        for u in inputs:
            if growth[u, y] <= 0:
                _state_space(eng, sol, svals, [y], [u], case)
            else:
                case("state space", "refused-both", u, y, "improper")
    # -- characteristic polynomial, order -----------------------------------
    try:
        de = eng.determinant()(svals)
        ratio = de / sol.det
        ok = np.all(np.isfinite(ratio)) and np.all(
            np.abs(ratio - ratio[0]) <= RTOL * np.abs(ratio[0])
        )
        ok = ok and abs(ratio[0]) > 0
        case(
            "determinant",
            "agree" if ok else "disagree",
            detail="" if ok else f"ratio {_show(ratio)}",
        )
    except eg.EomgenError as exc:
        case("determinant", "disagree", detail=str(exc), refused=type(exc).__name__)
    o_eng = eng.order
    case("order", "agree" if o_eng == o_orc else "disagree", detail=f"expected {o_orc} got {o_eng}")
    # -- gravity: static response -------------------------------------------
    if (
        "gravity" in feats
        or "free length" in feats
        or any(p.kind in ("cord", "contact") for p in net.parts)
    ):
        expect = static(net)
        if expect is not None:
            # eomgen's outputs are linear maps of the coordinates: with free lengths a
            # force's static value has a constant part they do not carry; compare positions
            preload = any(
                q.kind in ("cord", "contact")
                or (q.kind in ("spring", "tspring") and len(q.params) > 1)
                for q in net.parts
            )
            defined = [
                r
                for r, y in enumerate(specs)
                if y not in refused_outputs
                and not (
                    preload and any(t.what in ("force", "reaction") for t in net.outputs[r].terms)
                )
            ]
            try:
                got = eng.static([specs[r] for r in defined])
            except eg.EomgenError as exc:
                case("static", "disagree", detail=str(exc), refused=type(exc).__name__)
            else:
                scale = 1.0 + np.max(np.abs(expect))
                for r, b in zip(defined, got, strict=True):
                    y, a = specs[r], expect[r]
                    ok = abs(a - b) <= RTOL * scale
                    case(
                        "static",
                        "agree" if ok else "disagree",
                        "g",
                        y,
                        "" if ok else f"expected {a:.6g} got {b:.6g}",
                    )
    return cases


def _state_space(eng, sol, svals, outputs, inputs, case) -> None:
    if not outputs:
        return
    use_inputs = None if list(inputs) == list(eng.net.inputs) else list(inputs)
    try:
        f, names = eng.state_space(outputs, use_inputs)
        H = f(svals)
    except eg.EomgenError as exc:
        if len(outputs) > 1:  # find which outputs are refused
            for y in outputs:
                _state_space(eng, sol, svals, [y], inputs, case)
            return
        for u in inputs:
            case(
                "state space",
                "disagree",
                u,
                outputs[0],
                f"{type(exc).__name__}: {exc}",
                refused=type(exc).__name__,
            )
        return
    for r, y in enumerate(outputs):
        for u in inputs:
            if u not in names:
                case(
                    "state space",
                    "disagree",
                    u,
                    y,
                    f"input {u} missing from {names}",
                    refused="missing",
                )
                continue
            got = H[:, r, names.index(u)]
            expect = sol.response[u, y]
            if _close(got, expect):
                case("state space", "agree", u, y)
            else:
                case("state space", "disagree", u, y, f"expected {_show(expect)} got {_show(got)}")


def tally(cases: list[Case]) -> dict[str, dict[str, int]]:
    """Counts by class: every route, every network feature, every defect class."""
    out: dict[str, dict[str, int]] = {}

    def add(key: str, c: Case) -> None:
        row = out.setdefault(key, {"cases": 0, "agree": 0, "refused-both": 0, "disagree": 0})
        row["cases"] += 1
        row[c.status] += 1

    for c in cases:
        add("all", c)
        add(f"route: {c.route}", c)
        for f in c.features:
            add(f"network: {f}", c)
        if c.defect:
            add(f"defect: {c.defect}", c)
    return out


class _Timeout(Exception):
    pass


def _alarm(signum, frame):  # pragma: no cover - only when a network hangs
    raise _Timeout


def safe_run(
    net: Network,
    n_s: int = 5,
    numbers: bool = False,
    radicals: bool = False,
    timeout: int = 0,
) -> list[Case]:
    """Like :func:`run_network`, but an unexpected exception becomes one disagreement.

    ``timeout`` (seconds, Unix main thread only; 0: none) bounds the work on one
    network: a network that takes longer is one disagreement of class "timeout".
    """
    import signal

    if timeout:
        old = signal.signal(signal.SIGALRM, _alarm)
        signal.alarm(timeout)
    try:
        return run_network(net, n_s, numbers, radicals)
    except _Timeout:
        return [
            Case(
                net.label,
                "crash",
                status="disagree",
                defect="timeout",
                detail=f"more than {timeout} s on this network",
                features=features(net),
            )
        ]
    except Exception as exc:
        tb = traceback.format_exc(limit=3)
        return [
            Case(
                net.label,
                "crash",
                status="disagree",
                defect="unexplained",
                detail=f"{exc!r}\n{tb}",
                features=features(net),
            )
        ]
    finally:
        if timeout:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, old)
