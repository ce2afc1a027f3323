"""Discrepancy workflow core: locate where a model and a measured flight disagree, name the
missing effect, and measure how much adding it closes the gap on held-out data.

Pure NumPy/SciPy and model-agnostic. A *model* is any object with

- ``channels``: tuple of channel names;
- ``measured() -> {channel: (n,) array}`` (NaN where a channel is undefined);
- ``predict(effects: {id: value}) -> {channel: (n,) array}``;
- ``candidates() -> {id: effect}``, each effect with ``id``, ``description``, ``neutral``
  (the value meaning "absent") and ``search`` (lo, hi), one parameter per effect;
- ``skipped``: {id: reason} for catalogue effects this log cannot support;
- ``conditions() -> {name: (n,) array}`` (flight conditions for locating the gap).

uav_sim.equation_error.AirframeModel is one (a simulator airframe on a flight). The
workflow (``airdata discrepancy``) joins them; this module never imports the simulator.

Method (equation error, forward stepwise selection with cross-validation):

1. Residuals r_c = measured - predicted per channel, each scaled by its RMS under the
   nominal model (so that every channel starts with equal weight: no single sensor's
   tiny noise makes its slow residual structure look infinitely significant).
2. The flight is cut into time blocks (``block_s``, 30 s: longer than the residuals'
   correlation time) dealt round-robin into ``folds`` folds. For each candidate effect,
   its one parameter is fitted (bounded 1-D search on a grid, then Brent) on the other
   folds and the scaled sum of squares is evaluated on the held-out fold: each block is
   predicted by a fit that never saw it.
3. Score = relative reduction of the held-out sum of squares. An effect is *significant*
   if (a) the score is at least ``min_gain``; (b) the Bayesian information criterion with
   an effective sample size n (1 - rho)/(1 + rho) (rho: lag-1 autocorrelation of the
   residual) falls by at least ``-max_delta_bic`` (10: "very strong"); (c) the held-out
   fit improves in at least folds - 1 of the folds; and (d) it closes at least
   ``min_gap_reduction`` of some channel's held-out gap, by at least that channel's
   ``resolution`` (model attribute; physical units): statistical significance alone is
   not enough when a sensor is nearly noise-free. The paired t statistic of the per-block
   improvements is reported too. The best-scoring significant effect is named; if there
   is none, "no missing effect found".
4. With the named effect in the model (its value refitted in each fold, with the new
   candidate, by coordinate descent), the search repeats, up to ``max_effects``.

A model may also have *nuisance* parameters (``nuisance_size``; ``predict(effects,
nuisance)``), e.g. a wind correction: they are refitted with every candidate and fold by
linear least squares on their Jacobian at the nominal model (profiled out), after a
Gauss-Newton fit under the nominal model.

The gap per channel is the RMS of the residual, smoothed over ``smooth_s`` (1 s moving
average) so that the sensors' white noise, which no model predicts, does not hide the
systematic disagreement; the raw RMS is reported too. Both on held-out blocks.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.optimize import minimize_scalar


@dataclasses.dataclass(frozen=True)
class WorkflowSettings:
    block_s: float = 30.0  # s, cross-validation block
    folds: int = 5
    min_gain: float = 0.02  # relative held-out reduction of the scaled sum of squares
    min_gap_reduction: float = 0.2  # ... and of at least one channel's held-out gap (practical relevance)
    max_delta_bic: float = -10.0  # BIC change (effective n) at most this ("very strong" evidence)
    max_effects: int = 3
    smooth_s: float = 1.0  # s, moving average for the gap
    grid: int = 13  # grid points of the 1-D search before Brent

    def __post_init__(self) -> None:
        if self.folds < 2 or self.block_s <= 0.0 or self.max_effects < 0 or self.grid < 3:
            raise ValueError("folds >= 2, block_s > 0, max_effects >= 0 and grid >= 3 are required")


@dataclasses.dataclass
class Candidate:
    id: str
    description: str
    value: float  # fitted on all data (with the effects named before it)
    fold_values: list[float]
    score: float  # relative held-out reduction of the scaled sum of squares
    t_stat: float
    delta_bic: float
    folds_improved: int
    gap_reduction: float  # largest relative reduction of a channel's held-out gap
    significant: bool

    def as_json(self) -> dict:
        return {"value": self.value, "score": self.score, "t": self.t_stat, "delta_bic": self.delta_bic,
                "folds_improved": self.folds_improved, "gap_reduction": self.gap_reduction,
                "significant": self.significant,
                "fold_values": self.fold_values}


@dataclasses.dataclass
class Round:
    base: dict[str, float]  # effects in the model during this round
    candidates: list[Candidate]  # best first
    named: str | None


@dataclasses.dataclass
class Result:
    rounds: list[Round]
    named: list[str]
    parameters: dict[str, float]
    gap_before: dict[str, float]
    gap_after: dict[str, float]
    rms_before: dict[str, float]
    rms_after: dict[str, float]
    skipped: dict[str, str]
    sigma: dict[str, float]
    residual_before: dict[str, np.ndarray]  # held-out (cross-validated) residuals, physical units
    residual_after: dict[str, np.ndarray]
    locate: dict
    n_blocks: int

    @property
    def ranking(self) -> dict[str, float]:
        """First round's score per candidate (what each effect alone explains), best first."""
        return {c.id: c.score for c in self.rounds[0].candidates} if self.rounds else {}


def _smooth(x: np.ndarray, n: int) -> np.ndarray:
    """Centred moving average over n samples, ignoring NaN (NaN where no finite sample)."""
    if n <= 1:
        return x
    ok = np.isfinite(x)
    kernel = np.ones(n)
    num = np.convolve(np.where(ok, x, 0.0), kernel, mode="same")
    den = np.convolve(ok.astype(float), kernel, mode="same")
    with np.errstate(invalid="ignore", divide="ignore"):
        out = num / den
    out[~ok] = np.nan
    return out


def _rms(x: np.ndarray) -> float:
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x * x))) if x.size else float("nan")


class Workflow:
    def __init__(self, model, t: np.ndarray, settings: WorkflowSettings = WorkflowSettings()):
        self.model, self.settings = model, settings
        self.t = np.asarray(t, dtype=float)
        self.channels = tuple(model.channels)
        self.meas = model.measured()
        self.cands = model.candidates()
        self.resolution = dict(getattr(model, "resolution", {}) or {})
        # blocks and folds
        rel = self.t - self.t[0]
        # whole blocks; a trailing remainder shorter than half a block joins the last one
        self.n_blocks = max(1, int(round(rel[-1] / settings.block_s)))
        self.block = np.clip(np.floor(rel / settings.block_s).astype(int), 0, self.n_blocks - 1)
        self.fold_of_block = np.arange(self.n_blocks) % settings.folds
        self.fold = self.fold_of_block[self.block]
        self.smooth_n = max(1, int(round(settings.smooth_s / max(np.median(np.diff(self.t)), 1e-9))))
        self.train_masks = {k: self.fold_of_block != k for k in range(settings.folds)}
        self.train_masks["all"] = np.ones(self.n_blocks, dtype=bool)
        # channel scales and the nuisance (e.g. wind correction) under the nominal model
        self.nu = int(getattr(model, "nuisance_size", 0) or 0)
        self.nuisance = np.zeros(self.nu) if self.nu else None
        self.sigma = {c: 1.0 for c in self.channels}
        self._set_sigma()
        if self.nu:
            for _ in range(8):  # Gauss-Newton on the nuisance alone, all data
                self._linearise()
                r, _ = self._scaled({})
                delta = self._solve("all", r)[0]
                self.nuisance = self.nuisance + delta
                self._set_sigma()
                if np.max(np.abs(delta)) < 1e-3:
                    break
            self._linearise()

    def _set_sigma(self) -> None:
        pred = self.model.predict({}, self.nuisance) if self.nu else self.model.predict({})
        for c in self.channels:
            s = _rms(self.meas[c] - pred[c])
            self.sigma[c] = s if s > 0.0 and math.isfinite(s) else 1.0

    # -- residuals, with the nuisance profiled out -------------------------------------
    def _predict(self, effects: dict[str, float]) -> dict[str, np.ndarray]:
        return self.model.predict(effects, self.nuisance) if self.nu else self.model.predict(effects)

    def _scaled(self, effects: dict[str, float], nuisance=None) -> tuple[np.ndarray, np.ndarray]:
        """(n, channels) residuals scaled by the nominal RMS, 0 where undefined, and the mask."""
        pred = (self.model.predict(effects, nuisance) if nuisance is not None else self._predict(effects))
        r = np.column_stack([(self.meas[c] - pred[c]) / self.sigma[c] for c in self.channels])
        ok = np.isfinite(r)
        return np.where(ok, r, 0.0), ok

    def _linearise(self) -> None:
        """Jacobian of the scaled residual w.r.t. the nuisance at the nominal model, and a
        QR factorisation of it per training set (each fold's and all data)."""
        h = 0.05
        r0, ok = self._scaled({}, self.nuisance)
        cols = []
        for j in range(self.nu):
            step = self.nuisance.copy()
            step[j] += h
            rj, okj = self._scaled({}, step)
            cols.append(np.where(ok & okj, (r0 - rj) / h, 0.0))  # d(prediction)/d nuisance, scaled
        self.J = np.stack(cols, axis=-1)  # (n, C, nu)
        ridge = np.eye(self.nu) / 3.0  # a weak prior: corrections of a few m/s at most
        self.qr = {}
        for key, blocks in self.train_masks.items():
            rows = blocks[self.block]
            A = np.vstack([self.J[rows].reshape(-1, self.nu), ridge])
            self.qr[key] = np.linalg.qr(A)

    def _solve(self, key, r: np.ndarray) -> tuple[np.ndarray, float]:
        """Nuisance step fitted on training set ``key`` and that set's remaining SSE."""
        rows = self.train_masks[key][self.block]
        rt = r[rows].ravel()
        Q, Rm = self.qr[key]
        qtr = Q[: rt.size].T @ rt
        return np.linalg.solve(Rm, qtr), float(rt @ rt - qtr @ qtr)

    def _corrected(self, effects: dict[str, float], key) -> np.ndarray:
        """Scaled residuals (n, C) with the nuisance fitted on training set ``key``."""
        r, _ = self._scaled(effects)
        if not self.nu:
            return r
        delta, _ = self._solve(key, r)
        return r - self.J @ delta

    def _train_sse(self, effects: dict[str, float], key) -> float:
        r, _ = self._scaled(effects)
        if not self.nu:
            return float((r[self.train_masks[key][self.block]] ** 2).sum())
        return self._solve(key, r)[1]

    def _block_sse(self, effects: dict[str, float], key) -> np.ndarray:
        r = self._corrected(effects, key)
        return np.bincount(self.block, weights=(r * r).sum(axis=1), minlength=self.n_blocks)

    def _fit1(self, base: dict[str, float], name: str, key) -> float:
        """The value of effect ``name`` minimising the training SSE of set ``key``."""
        lo, hi = self.cands[name].search

        def cost(v: float) -> float:
            return self._train_sse({**base, name: v}, key)

        grid = np.linspace(lo, hi, self.settings.grid)
        costs = [cost(v) for v in grid]
        i = int(np.argmin(costs))
        a, b = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
        res = minimize_scalar(cost, bounds=(a, b), method="bounded",
                              options={"xatol": 1e-5 * (hi - lo)})
        return float(res.x) if res.fun <= costs[i] else float(grid[i])

    def _fit(self, base: dict[str, float], name: str, key, sweeps: int = 2) -> dict[str, float]:
        """Fit ``name`` together with the effects already in ``base`` (coordinate descent)."""
        current = dict(base)
        current[name] = self._fit1({k: v for k, v in current.items() if k != name}, name, key)
        for _ in range(sweeps - 1 if base else 0):
            for k in list(base) + [name]:
                current[k] = self._fit1({j: v for j, v in current.items() if j != k}, k, key)
        return current

    def _cv(self, fits: list[dict[str, float]]) -> np.ndarray:
        """Held-out SSE per block, each fold evaluated with its own fitted effects and nuisance."""
        out = np.zeros(self.n_blocks)
        for k, eff in enumerate(fits):
            held = self.fold_of_block == k
            out[held] = self._block_sse(eff, k)[held]
        return out

    def _cv_residuals(self, fits: list[dict[str, float]]) -> dict[str, np.ndarray]:
        """Held-out residuals in physical units (NaN where undefined)."""
        out = {c: np.full(len(self.t), np.nan) for c in self.channels}
        for k, eff in enumerate(fits):
            r = self._corrected(eff, k)
            held = self.fold == k
            for i, c in enumerate(self.channels):
                phys = r[:, i] * self.sigma[c]
                phys[~np.isfinite(self.meas[c])] = np.nan
                out[c][held] = phys[held]
        return out

    def _n_eff(self, effects: dict[str, float]) -> float:
        r = self._corrected(effects, "all").sum(axis=1)
        r = r - r.mean()
        rho = float(np.clip(np.dot(r[1:], r[:-1]) / max(np.dot(r, r), 1e-300), 0.0, 0.99))
        return len(r) * (1.0 - rho) / (1.0 + rho)

    # -- the workflow --------------------------------------------------------------------
    def _gap(self, residuals: dict[str, np.ndarray]) -> dict[str, float]:
        """Per channel: RMS of the smoothed residual (the module docstring's gap)."""
        return {c: _rms(_smooth(residuals[c], self.smooth_n)) for c in self.channels}

    def _gaps(self, fits: list[dict[str, float]]) -> dict[str, float]:
        return self._gap(self._cv_residuals(fits))

    def run(self, progress=None) -> Result:
        """The whole workflow; ``progress(text)`` is called once per candidate and round."""
        st = self.settings
        folds = range(st.folds)
        base_fits: list[dict[str, float]] = [{} for _ in folds]
        base_full: dict[str, float] = {}
        base_cv = self._cv(base_fits)
        rounds: list[Round] = []
        named: list[str] = []
        while len(named) < st.max_effects:
            cands = []
            n_eff = self._n_eff(base_full)
            sse0_full = self._train_sse(base_full, "all")
            gaps0 = self._gaps(base_fits)
            for name, eff in self.cands.items():
                if name in named:
                    continue
                if progress:
                    progress(f"round {len(rounds) + 1}: {name}")
                fits = [self._fit(base_fits[k], name, k) for k in folds]
                cv = self._cv(fits)
                d = base_cv - cv
                score = float(d.sum() / max(base_cv.sum(), 1e-300))
                t_stat = float(d.mean() / (d.std(ddof=1) / math.sqrt(len(d)))) if d.std(ddof=1) > 0 else 0.0
                full = self._fit(base_full, name, "all")
                sse1_full = self._train_sse(full, "all")
                dbic = n_eff * math.log(max(sse1_full, 1e-300) / max(sse0_full, 1e-300)) + math.log(n_eff)
                improved = int(sum(d[self.fold_of_block == k].sum() > 0.0 for k in folds))
                gaps1 = self._gaps(fits)
                gap_red = max((1.0 - gaps1[c] / gaps0[c] for c in self.channels
                               if gaps0[c] > 0.0 and gaps0[c] - gaps1[c] >= self.resolution.get(c, 0.0)), default=0.0)
                sig = (score >= st.min_gain and dbic <= st.max_delta_bic and improved >= st.folds - 1
                       and gap_red >= st.min_gap_reduction)
                cands.append((Candidate(name, eff.description, full[name], [f[name] for f in fits], score, t_stat,
                                        dbic, improved, gap_red, sig), fits, full, cv))
            cands.sort(key=lambda c: -c[0].score)
            chosen = next((c for c in cands if c[0].significant), None)  # the best-scoring significant one
            rounds.append(Round(dict(base_full), [c[0] for c in cands], chosen[0].id if chosen else None))
            if chosen is None:
                break
            named.append(chosen[0].id)
            base_fits, base_full, base_cv = chosen[1], chosen[2], chosen[3]
        before = self._cv_residuals([{} for _ in folds])
        after = self._cv_residuals(base_fits)
        return Result(
            rounds=rounds, named=named, parameters={k: base_full[k] for k in named},
            gap_before=self._gap(before), gap_after=self._gap(after),
            rms_before={c: _rms(before[c]) for c in self.channels},
            rms_after={c: _rms(after[c]) for c in self.channels},
            skipped=dict(getattr(self.model, "skipped", {})), sigma=dict(self.sigma),
            residual_before=before, residual_after=after, locate=self.locate(before), n_blocks=self.n_blocks,
        )

    # -- where the disagreement is --------------------------------------------------------
    def locate(self, residual: dict[str, np.ndarray], bins: int = 5, worst: int = 3) -> dict:
        """Per channel: the worst time blocks and the RMS per quantile bin of each flight
        condition, of the smoothed residual (physical units)."""
        n = self.smooth_n
        conds = self.model.conditions(self.nuisance) if self.nu else self.model.conditions()
        out = {}
        for c in self.channels:
            r = _smooth(residual[c], n)
            ok = np.isfinite(r)
            sq = np.bincount(self.block[ok], weights=r[ok] ** 2, minlength=self.n_blocks)
            cnt = np.bincount(self.block[ok], minlength=self.n_blocks)
            block_rms = np.sqrt(np.divide(sq, cnt, out=np.zeros_like(sq), where=cnt > 0))
            order = np.argsort(-block_rms)[:worst]
            segments = [{"t_start": float(self.t[self.block == b][0]), "t_end": float(self.t[self.block == b][-1]),
                         "rms": float(block_rms[b])} for b in order if cnt[b] > 0]
            by_cond = {}
            for name, x in conds.items():
                good = ok & np.isfinite(x)
                if good.sum() < bins * 10:
                    continue
                edges = np.quantile(x[good], np.linspace(0.0, 1.0, bins + 1))
                idx = np.clip(np.searchsorted(edges, x[good], side="right") - 1, 0, bins - 1)
                rows = []
                for b in range(bins):
                    sel = r[good][idx == b]
                    if sel.size:
                        rows.append({"from": float(edges[b]), "to": float(edges[b + 1]),
                                     "mean": float(sel.mean()), "rms": _rms(sel)})
                spread = max(row["rms"] for row in rows) / max(min(row["rms"] for row in rows), 1e-300)
                by_cond[name] = {"bins": rows, "max_over_min_rms": float(spread)}
            out[c] = {"rms": _rms(r), "worst_segments": segments, "by_condition": by_cond}
        return out
