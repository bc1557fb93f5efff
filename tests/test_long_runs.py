"""What a long run's post-processing does: the touchdown windows by search (the same rows as a pass per
touchdown), the figures' envelope (every extreme kept, short runs drawn sample by sample), and log.npz
written uncompressed into its temporary file (the arrays as they were, no half file left)."""

from __future__ import annotations

import numpy as np
import pytest

from contourwalk.analysis.figures import THIN_ABOVE, envelope
from contourwalk.analysis.metrics import after_times


def loop_after(t, times, width):
    mask = np.zeros(len(t), bool)
    for ti in times:
        mask |= (t >= ti) & (t < ti + width)
    return mask


@pytest.mark.parametrize("width", [0.0, 0.001, 0.02, 0.1, 0.5])
def test_after_times_equals_a_pass_per_touchdown(width):
    rng = np.random.default_rng(3)
    t = np.arange(20_000) * 0.001
    times = np.sort(np.concatenate([rng.uniform(-0.2, 20.3, 40), t[[0, 5, 5, 19_999]], [7.0000001]]))
    got = after_times(t, times, width)
    assert np.array_equal(got, loop_after(t, times, width))
    assert got.any() == (width > 0)
    assert not after_times(t, [], width).any() and after_times(t[:0], times, width).shape == (0,)


def test_envelope_keeps_every_extreme_and_short_series_whole():
    y = np.sin(np.linspace(0, 60, THIN_ABOVE))
    assert np.array_equal(envelope(y), np.arange(THIN_ABOVE))  # a 20 s run is drawn sample by sample
    rng = np.random.default_rng(0)
    n = 300_001
    y = np.cumsum(rng.normal(size=n))
    y[123_457] = 1e6  # a spike, a NaN and an inf must be where they were
    y[200_000] = np.nan
    y[250_000] = -np.inf
    k = envelope(y, buckets=1000)
    assert len(k) <= 2 * 1000 + 4 and np.all(np.diff(k) > 0) and k[0] == 0 and k[-1] == n - 1
    assert {123_457, 200_000, 250_000} <= set(k.tolist())
    size = -(-n // 1000)
    finite = np.where(np.isfinite(y), y, 0.0)
    for b in (0, 411, n // size):  # each stretch's min and max are drawn
        seg = finite[b * size:(b + 1) * size]
        assert b * size + int(np.argmin(seg)) in set(k.tolist())
        assert b * size + int(np.argmax(seg)) in set(k.tolist())


def test_log_saved_uncompressed_and_whole(tmp_path):
    from contourwalk.hybrid.log import Log

    arrays = {"time": np.arange(5) * 0.001, "q": np.random.default_rng(1).normal(size=(5, 18)),
              "impact_landing": np.array(["L", "R"], dtype="U1")}
    path = tmp_path / "log.npz"
    Log.save(None, path, [], arrays=arrays)
    with np.load(path) as saved:
        assert sorted(saved.files) == sorted(arrays)
        for k, v in arrays.items():
            assert np.array_equal(saved[k], v) and saved[k].dtype == v.dtype
    import zipfile

    with zipfile.ZipFile(path) as z:
        assert {i.compress_type for i in z.infolist()} == {zipfile.ZIP_STORED}
    assert [p.name for p in tmp_path.iterdir()] == ["log.npz"]  # no temporary file left

    class Boom:
        def __array__(self, *a, **k):
            raise RuntimeError("fault while writing")

    path.write_bytes(b"earlier")
    with pytest.raises(RuntimeError):
        Log.save(None, path, [], arrays={"time": np.zeros(3), "bad": Boom()})
    assert path.read_bytes() == b"earlier" and [p.name for p in tmp_path.iterdir()] == ["log.npz"]
