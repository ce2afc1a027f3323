"""The discrepancy workflow core on a synthetic model with known effects (fixed seeds)."""
import dataclasses

import numpy as np
import pytest

from airdata_estimator.discrepancy import Workflow, WorkflowSettings


@dataclasses.dataclass(frozen=True)
class Effect:
    id: str
    description: str
    neutral: float
    search: tuple


EFFECTS = {
    "offset_a": Effect("offset_a", "constant added to channel a", 0.0, (-2.0, 2.0)),
    "gain_b": Effect("gain_b", "factor on channel b", 1.0, (0.5, 1.5)),
    "slope_a": Effect("slope_a", "channel a gains theta * x", 0.0, (-2.0, 2.0)),
    "burst_b": Effect("burst_b", "channel b gains theta in bursts", 0.0, (-2.0, 2.0)),
}


class ToyModel:
    """Channels a, b at 10 Hz over 600 s; a slow 'wind' nuisance in a (one slow sine and
    cosine over the flight: like a wind correction, it cannot make a constant)."""

    channels = ("a", "b")
    nuisance_size = 2
    skipped = {}

    def __init__(self, hidden: dict, seed: int, trend=(0.0, 0.0)):
        rng = np.random.default_rng(seed)
        self.t = np.arange(0.0, 600.0, 0.1)
        self.x = np.sin(2 * np.pi * self.t / 47.0) + 0.3 * rng.standard_normal(self.t.size)
        self.s = 3.0 + np.cos(2 * np.pi * self.t / 31.0)
        self.burst = (np.sin(2 * np.pi * self.t / 90.0) > 0.8).astype(float)
        truth = self._clean({**hidden}, np.array(trend, dtype=float))
        self._meas = {c: truth[c] + 0.1 * rng.standard_normal(self.t.size) for c in self.channels}

    def _clean(self, eff, nuisance):
        w = 2 * np.pi * self.t / 600.0
        a = (0.5 * self.x + eff.get("offset_a", 0.0) + eff.get("slope_a", 0.0) * self.x
             + nuisance[0] * np.sin(w) + nuisance[1] * np.cos(w))
        b = self.s * eff.get("gain_b", 1.0) + eff.get("burst_b", 0.0) * self.burst
        return {"a": a, "b": b}

    def measured(self):
        return self._meas

    def predict(self, effects, nuisance=None):
        return self._clean(effects, np.zeros(2) if nuisance is None else np.asarray(nuisance))

    def candidates(self):
        return EFFECTS

    def conditions(self, nuisance=None):
        return {"x": self.x, "s": self.s}


def _run(hidden, seed=1, trend=(0.0, 0.0), **settings):
    model = ToyModel(hidden, seed, trend)
    return Workflow(model, model.t, WorkflowSettings(**settings)).run()


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_null_names_nothing(seed):
    result = _run({}, seed)
    assert result.named == []
    assert result.gap_after == result.gap_before


def test_trend_is_absorbed_by_the_nuisance_not_named():
    """A slow drift the nuisance can represent is not an effect (as the wind correction)."""
    result = _run({}, 4, trend=(0.7, 0.4))
    assert result.named == []


@pytest.mark.parametrize("name, value, channel", [("offset_a", 0.3, "a"), ("gain_b", 1.1, "b"),
                                                  ("slope_a", -0.4, "a"), ("burst_b", 0.5, "b")])
def test_single_effect_named_and_gap_shrinks(name, value, channel):
    result = _run({name: value}, 5, trend=(0.2, 0.0))
    assert result.named[0] == name
    assert result.parameters[name] == pytest.approx(value, abs=0.05 * abs(value) + 0.01)
    assert result.gap_after[channel] < 0.5 * result.gap_before[channel]
    assert result.ranking[name] == max(result.ranking.values())


def test_two_effects_both_named():
    result = _run({"offset_a": 0.3, "gain_b": 0.9}, 6)
    assert set(result.named[:2]) == {"offset_a", "gain_b"}
    assert result.parameters["offset_a"] == pytest.approx(0.3, abs=0.02)
    assert result.parameters["gain_b"] == pytest.approx(0.9, abs=0.01)


def test_locate_finds_the_bursts():
    """The burst effect lives where the burst indicator is on: the worst segments and the
    largest bin spread point there."""
    model = ToyModel({"burst_b": 0.8}, 7)
    result = Workflow(model, model.t).run()
    worst = result.locate["b"]["worst_segments"][0]
    inside = model.burst[(model.t >= worst["t_start"]) & (model.t < worst["t_end"])]
    assert inside.mean() > 0.1


def test_max_effects_zero_names_nothing_but_ranks():
    result = _run({"offset_a": 0.3}, 8, max_effects=0)
    assert result.named == [] and result.rounds == []


def test_settings_are_checked():
    with pytest.raises(ValueError):
        WorkflowSettings(folds=1)
