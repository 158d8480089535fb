"""The searches of `scripts/optimize`, each a well-kept library driven in batches through the Rust
evaluator (stirling.evaluator):

- one objective: scipy's differential evolution (vectorized: each generation is one batch; its
  constraint handling is Lampinen's feasibility rules; choices are integer variables), then an
  SLSQP polish of the real variables whose gradients are central differences, one batch of 2k+1
  points an iteration;
- two or more: pymoo's NSGA-II (each generation one batch; constraints by its
  constraint-domination), the front its non-dominated feasible points.

Every evaluated point is kept (Search.points), for the CSV, the convergence and the plots.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .design import Design
from .evaluator import REFUSED

PENALTY = 1e10        # the objective of a refused point (minimisation form, normalised)
FD_STEP = 1e-5        # central-difference step, as a fraction of each variable's range


@dataclass
class Points:
    """Every evaluated design point: x (design values), y (outputs), flags, what asked for it."""
    x: list = field(default_factory=list)
    y: list = field(default_factory=list)
    flags: list = field(default_factory=list)
    stage: list = field(default_factory=list)

    def arrays(self):
        return (np.array(self.x), np.array(self.y), np.array(self.flags, dtype=int), np.array(self.stage))


class BudgetSpent(Exception):
    """The polish has used the rest of the budget."""


class Infeasible(Exception):
    """No evaluated point meets the constraints; `index` is the least-violating one."""

    def __init__(self, index: int, violation: float):
        super().__init__(f"no point meets the constraints (least violation {violation:.3g})")
        self.index, self.violation = index, violation


class Search:
    """The design's objectives and constraints on an evaluator, in normalised minimisation form:
    each objective sign·f/|f_base|, each constraint slack/|limit| (>= 0 where met)."""

    def __init__(self, design: Design, evaluate, base_outputs: dict[str, float]):
        self.design, self.evaluate = design, evaluate
        self.names = design.outputs
        self.obj = [self.names.index(o.name) for o in design.objectives]
        self.sign = np.array([-1.0 if o.sense == "max" else 1.0 for o in design.objectives])
        self.scale = np.array([abs(base_outputs[o.name]) or 1.0 for o in design.objectives])
        self.con = [self.names.index(c.name) for c in design.constraints]
        self.points = Points()
        self.stage = "search"
        self._cache: dict[bytes, tuple] = {}
        self.history: list[dict] = []
        self.limit: int | None = None   # evaluations allowed (the polish's share of the budget)
        self.best: int | None = None    # the best feasible point of the first objective so far
        self.least_violation = math.inf

    def _update_best(self, start: int, y, flags) -> None:
        if len(self.obj) != 1:
            return
        v = self.violation(y, flags)
        self.least_violation = min(self.least_violation, float(v.min()))
        f = np.where(self.feasible(y, flags), self.objective(y, flags)[:, 0], np.inf)
        i = int(np.argmin(f))
        if math.isfinite(f[i]) and (self.best is None or f[i] < self._best_value):
            self.best, self._best_value = start + i, float(f[i])

    # --- evaluation ---------------------------------------------------------------------------

    def outputs(self, x) -> tuple[np.ndarray, np.ndarray]:
        """Outputs (n, M) and flags of design vectors x (n, k); every new point is recorded."""
        x = np.atleast_2d(np.asarray(x, float)).copy()
        if x.shape[0] == 0:
            return np.empty((0, len(self.names))), np.empty(0, dtype=int)
        for j, v in enumerate(self.design.variables):
            if v.choice:
                x[:, j] = np.round(x[:, j])
        keys = [row.tobytes() for row in x]
        todo = [key for key in dict.fromkeys(keys) if key not in self._cache]
        if todo:
            if self.limit is not None and len(self.points.x) + len(todo) > self.limit:
                raise BudgetSpent()
            rows = np.array([np.frombuffer(key) for key in todo])
            y, flags = self.evaluate(self.design.rows(rows))
            start = len(self.points.x)
            for key, xr, yr, fr in zip(todo, rows, y, flags):
                self._cache[key] = (yr, int(fr))
                self.points.x.append(xr)
                self.points.y.append(yr)
                self.points.flags.append(int(fr))
                self.points.stage.append(self.stage)
            self._update_best(start, y, flags)
        y = np.array([self._cache[key][0] for key in keys])
        flags = np.array([self._cache[key][1] for key in keys], dtype=int)
        return y, flags

    def objective(self, y, flags) -> np.ndarray:
        f = self.sign * y[:, self.obj] / self.scale
        f[(flags & REFUSED) != 0] = PENALTY
        return f

    def slack(self, y, flags) -> np.ndarray:
        c = self.design.constraints
        if not c:
            return np.zeros((len(y), 0))
        g = np.column_stack([k.slack(y[:, i]) / k.scale for k, i in zip(c, self.con)])
        g[(flags & REFUSED) != 0] = -PENALTY
        return g

    def feasible(self, y, flags) -> np.ndarray:
        return ((flags & REFUSED) == 0) & np.all(self.slack(y, flags) >= 0, axis=1)

    def violation(self, y, flags) -> np.ndarray:
        return np.sum(np.maximum(0.0, -self.slack(y, flags)), axis=1)

    def least_violating(self) -> Infeasible:
        _, y, flags, _ = self.points.arrays()
        v = self.violation(y, flags)
        i = int(np.argmin(v))
        return Infeasible(i, float(v[i]))

    # --- one objective --------------------------------------------------------------------------

    def _record(self, stage: str, step: int) -> None:
        i = self.best
        self.history.append({"stage": stage, "step": step, "evaluations": len(self.points.x),
                             "best": None if i is None else float(self.points.y[i][self.obj[0]]),
                             "least_violation": self.least_violation})

    def single(self, budget: int, seed: int) -> int:
        """Differential evolution, then the SLSQP polish; the index of the optimum in points."""
        from scipy.optimize import NonlinearConstraint, differential_evolution

        variables = self.design.variables
        k = len(variables)
        popsize = 15
        size = popsize * k
        maxiter = max(2, int(0.8 * budget / size) - 1)

        def energy(xt):
            y, flags = self.outputs(np.asarray(xt).T)
            return self.objective(y, flags)[:, 0]

        def slack(xt):
            y, flags = self.outputs(np.asarray(xt).T)
            return self.slack(y, flags).T

        constraints = ([NonlinearConstraint(slack, 0.0, np.inf)] if self.design.constraints else [])
        generation = [0]

        def callback(intermediate_result):
            generation[0] += 1
            self._record("differential evolution", generation[0])

        self.stage = "differential evolution"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "delta_grad == 0.0" and friends: the result is checked
            differential_evolution(
                energy, self.design.bounds, strategy="best1bin", maxiter=maxiter, popsize=popsize,
                tol=1e-3, mutation=(0.5, 1.0), recombination=0.7, rng=np.random.default_rng(seed),
                callback=callback, polish=False, init="latinhypercube",
                constraints=constraints, integrality=[v.choice for v in variables], vectorized=True,
                updating="deferred")
        if self.best is None:
            raise self.least_violating()
        self.stage = "polish"
        self.limit = max(len(self.points.x) + 1, budget)
        try:
            self.polish(np.array(self.points.x[self.best]))
        except BudgetSpent:
            pass
        self.limit = None
        self._record("polish", 1)
        return self.best

    def polish(self, x0: np.ndarray) -> None:
        """SLSQP on the real variables in [0, 1] each, from x0, with batched central differences."""
        from scipy.optimize import minimize

        reals = [j for j, v in enumerate(self.design.variables) if not v.choice]
        if not reals:
            return
        low = np.array([self.design.variables[j].low for j in reals])
        span = np.array([self.design.variables[j].high for j in reals]) - low
        n = len(reals)
        cache: dict[bytes, tuple] = {}

        def at(z):
            key = np.asarray(z, float).tobytes()
            if key not in cache:
                z = np.clip(np.asarray(z, float), 0.0, 1.0)
                h = np.full(n, FD_STEP)
                up, down = np.minimum(z + h, 1.0), np.maximum(z - h, 0.0)
                stencil = [z] + [np.where(np.arange(n) == i, up, z) for i in range(n)] + \
                    [np.where(np.arange(n) == i, down, z) for i in range(n)]
                x = np.tile(x0, (len(stencil), 1))
                x[:, reals] = low + np.array(stencil) * span
                y, flags = self.outputs(x)
                values = np.column_stack([self.objective(y, flags), self.slack(y, flags)])
                width = (up - down)[:, None]
                grad = (values[1:n + 1] - values[n + 1:]) / width
                cache[key] = (values[0], grad)
            return cache[key]

        # copies: SLSQP may write into the arrays it is given
        constraints = [{"type": "ineq", "fun": lambda z, i=i: float(at(z)[0][1 + i]),
                        "jac": lambda z, i=i: at(z)[1][:, 1 + i].copy()} for i in range(len(self.design.constraints))]
        z0 = (x0[reals] - low) / span
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.polished = minimize(lambda z: float(at(z)[0][0]), z0, jac=lambda z: at(z)[1][:, 0].copy(), method="SLSQP",
                     bounds=[(0.0, 1.0)] * n, constraints=constraints,
                     options={"maxiter": 100, "ftol": 1e-10})

    # --- two or more objectives -----------------------------------------------------------------

    def front(self, budget: int, seed: int) -> np.ndarray:
        """NSGA-II; the indices in points of the final non-dominated feasible set."""
        from pymoo.algorithms.moo.nsga2 import NSGA2
        from pymoo.core.callback import Callback
        from pymoo.core.problem import Problem
        from pymoo.optimize import minimize

        search = self
        variables = self.design.variables
        n_obj, n_con = len(self.obj), len(self.design.constraints)

        class Model(Problem):
            def __init__(self):
                super().__init__(n_var=len(variables), n_obj=n_obj, n_ieq_constr=n_con,
                                 xl=np.array([v.low for v in variables]), xu=np.array([v.high for v in variables]))

            def _evaluate(self, x, out, *args, **kwargs):
                y, flags = search.outputs(x)
                out["F"] = search.objective(y, flags)
                if n_con:
                    out["G"] = -search.slack(y, flags)

        class Record(Callback):
            def notify(self, algorithm):
                opt = algorithm.opt
                feasible = [] if opt is None else [p for p in opt if p.feas]
                search.history.append({"stage": "NSGA-II", "step": algorithm.n_gen,
                                       "evaluations": len(search.points.x), "front": len(feasible),
                                       "F": np.array([p.F for p in feasible]) if feasible else None})

        pop = int(min(100, max(20, budget // 40)))
        generations = max(2, budget // pop)
        self.stage = "NSGA-II"
        result = minimize(Model(), NSGA2(pop_size=pop, eliminate_duplicates=True), ("n_gen", generations),
                          seed=seed, callback=Record(), verbose=False)
        if result.X is None:
            raise self.least_violating()
        x = np.atleast_2d(result.X)
        index = {row.tobytes(): i for i, row in enumerate(np.array(self.points.x))}
        rounded = x.copy()
        for j, v in enumerate(variables):
            if v.choice:
                rounded[:, j] = np.round(rounded[:, j])
        found = strictly_non_dominated(self, [index[row.tobytes()] for row in rounded])
        order = np.argsort(np.array(self.points.y)[found, self.obj[0]])
        self._hypervolumes()
        return np.array(found)[order]

    def _hypervolumes(self) -> None:
        """Each generation's hypervolume, in the normalised objectives, against the worst point of
        every generation's front (pymoo's HV)."""
        from pymoo.indicators.hv import HV

        fronts = [h["F"] for h in self.history if h.get("F") is not None]
        if not fronts:
            return
        every = np.vstack(fronts)
        low, high = every.min(axis=0), every.max(axis=0)
        span = np.where(high > low, high - low, 1.0)
        hv = HV(ref_point=np.full(every.shape[1], 1.1))
        for h in self.history:
            F = h.pop("F", None)
            h["hypervolume"] = None if F is None else float(hv((F - low) / span))


def strictly_non_dominated(search: Search, found: list[int], tolerance: float = 1e-6) -> list[int]:
    """The points of `found` that no other point of it dominates once differences below
    `tolerance` of each objective's span count as ties: NSGA-II keeps the extremes of its front
    by crowding distance, and a point a hair beyond a bound in one objective (1e-14) but worse in
    the others is non-dominated only in that hair; this drops such weakly dominated points."""
    _, y, flags, _ = search.points.arrays()
    f = search.objective(y[found], flags[found])
    tol = tolerance * np.maximum(f.max(axis=0) - f.min(axis=0), np.finfo(float).tiny)
    keep = []
    for i in range(len(found)):
        no_worse = np.all(f <= f[i] + tol, axis=1)
        better = np.any(f < f[i] - tol, axis=1)
        if not np.any(no_worse & better):
            keep.append(found[i])
    return keep


def sensitivities(search: Search, x: np.ndarray) -> tuple[list[str], np.ndarray]:
    """The normalised gradient (x_j / y_i) ∂y_i/∂x_j of each output the search uses with respect to
    each real varied variable at x, by central differences (one-sided at a bound): a 1 % change of
    x_j changes y_i by that many %. Choices get NaN."""
    variables = search.design.variables
    k, m = len(variables), len(search.names)
    stencil, plan = [], []
    for j, v in enumerate(variables):
        if v.choice:
            plan.append(None)
            continue
        h = FD_STEP * 10 * (v.high - v.low)
        up, down = min(x[j] + h, v.high), max(x[j] - h, v.low)
        a, b = x.copy(), x.copy()
        a[j], b[j] = up, down
        plan.append((len(stencil), up - down))
        stencil += [a, b]
    out = np.full((m, k), math.nan)
    stage, search.stage = search.stage, "sensitivity"
    y0, _ = search.outputs(x[None, :])
    if stencil:
        y, _ = search.outputs(np.array(stencil))
        for j, p in enumerate(plan):
            if p is not None:
                i, width = p
                out[:, j] = (y[i] - y[i + 1]) / width * x[j] / y0[0]
    search.stage = stage
    return search.names, out
