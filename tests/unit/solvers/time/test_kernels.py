"""The compiled RK4's parts: streamed extremes and decay time, rest, threads, backends, caching."""

import hashlib
import importlib
import subprocess
import sys

import numba
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import biqs
from biqs import _jit
from biqs.design import impulse_metrics
from biqs.solvers.time import lanes, rk4_kernel
from biqs.solvers.time.observation import decay_time
from biqs.status import Status, computed

# the module (the package's name impulse_metrics is the function)
impulse_metrics_module = importlib.import_module("biqs.design.metrics.impulse")

samples = arrays(np.float64, st.integers(1, 60),
                 elements=st.floats(-1.0, 1.0, allow_nan=False, allow_subnormal=False))


def streamed(u: np.ndarray, dt: float, drift: float = 0.0) -> np.ndarray:
    """The kernel's extremes of the samples ``u`` (lanes' functions run as Python)."""
    track = np.empty((lanes.TRACKED, 1))
    lanes.start(track)
    for k, x in enumerate(u):
        lanes.observe(track, 0, k, k * dt, x, 0.0, x, -x, 2 * x, 0.0, drift)
    out = np.full(len(lanes.COLUMNS), np.nan)
    lanes.finish(track, 0, out, u.size - 1, dt)
    return out


@settings(max_examples=300, deadline=None)
@given(u=samples, dt=st.floats(1e-3, 1.0))
def test_streamed_extremes_and_decay_time_equal_those_of_the_whole_history(u, dt):
    """The running maximum and last exceedance give the history's decay time exactly,
    also when the maximum comes late (the threshold then rises after exceedances)."""
    out = streamed(u, dt, drift=0.5)
    t = np.arange(u.size) * dt
    assert out[lanes.DECAY] == decay_time(t, np.abs(u))
    assert out[lanes.UTOP] == u.max() and out[lanes.UBOTTOM] == u.min()
    assert out[lanes.V2] == np.max(np.abs(u)) and out[lanes.A1] == np.max(np.abs(2 * u))
    assert out[lanes.Y1] == np.max(np.abs(u - t * 0.5))


def test_late_maximum_moves_the_last_exceedance():
    # 0.01 exceeds 2 % of the running maximum 0.1 at first, not of the final maximum 1.0
    u = np.array([0.0, 0.1, 0.01, 0.005, 1.0, 0.5, 0.03, 0.01, 0.0])
    out = streamed(u, 0.1)
    # last above 0.02: sample 6 (0.03); next 0.01: 0.6 + 0.1 * (0.03 - 0.02) / (0.03 - 0.01)
    assert out[lanes.DECAY] == pytest.approx(0.65, rel=1e-14)


def test_a_design_at_rest_has_zero_metrics_and_no_decay():
    batch = impulse_metrics({"k": [1200.0, 1500.0]}, impulse=0.0, t_end=1.0, backend="compiled")
    assert list(batch.status) == [Status.OK, Status.OK]
    for name in ("max_abs_y1", "max_abs_v2", "max_abs_a1", "decay_time", "max_abs_u"):
        assert list(batch.values[name]) == [0.0, 0.0]
    assert list(batch.values["stroke_margin"]) == [1.0, 1.0]


def test_results_do_not_depend_on_the_thread_count_or_the_block():
    rng = np.random.default_rng(2)
    designs = {"k": rng.uniform(100, 2000, 41), "n": rng.integers(2, 5, 41)}
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = impulse_metrics(designs, impulse=3.0, t_end=2.0, backend="compiled")
    finally:
        numba.set_num_threads(threads)
    every = impulse_metrics(designs, impulse=3.0, t_end=2.0, backend="compiled")
    assert Status.LINKAGE_LIMIT in one.status and computed(one.status).any()
    np.testing.assert_array_equal(one.status, every.status)
    for name, value in one.values.items():
        np.testing.assert_array_equal(value, every.values[name])
    # a design alone (its block of LANES without the others) gives the same numbers
    alone = impulse_metrics({k: v[35:36] for k, v in designs.items()}, impulse=3.0, t_end=2.0,
                            backend="compiled")
    for name, value in alone.values.items():
        np.testing.assert_array_equal(value, every.values[name][35:36])


def test_a_design_that_leaves_the_range_gets_the_reference_message():
    designs = {"k": np.array([1200.0, 100.0, 1500.0])}
    got = impulse_metrics(designs, impulse=3.0, t_end=2.0, backend="compiled")
    ref = impulse_metrics(designs, impulse=3.0, t_end=2.0, backend="numpy")
    assert got.status[1] == Status.LINKAGE_LIMIT and ref.status[1] == Status.LINKAGE_LIMIT
    assert got.message[1] == ref.message[1] and "u_max (rods straight, s = 0)" in got.message[1]
    assert np.all(np.isnan([v[1] for v in got.values.values()]))
    one = impulse_metrics({"k": np.array([100.0])}, impulse=3.0, t_end=2.0, backend="numpy")
    assert one.message[0] == ref.message[1]        # alone as in a batch


@pytest.fixture
def paths_taken(monkeypatch):
    """The names of the paths (compiled, numpy) that impulse_metrics runs, in order, with
    every kernel marked compiled and no background compile."""
    calls = []
    for name in ("compiled_metrics", "numpy_metrics"):
        original = getattr(impulse_metrics_module, name)
        monkeypatch.setattr(impulse_metrics_module, name,
                            lambda *a, _f=original, _n=name, **k: calls.append(_n) or _f(*a, **k))
    monkeypatch.setattr(_jit, "start_background_warmup", lambda: None)
    monkeypatch.setattr(_jit, "is_warm", lambda module, law=None: True)
    return calls


def test_auto_takes_the_kernel_when_compiled_and_numpy_for_small_work_otherwise(monkeypatch,
                                                                              paths_taken):
    designs = {"k": np.array([1200.0, 1500.0])}
    calls = paths_taken
    warm = impulse_metrics(designs, t_end=1.0)
    monkeypatch.setattr(_jit, "is_warm", lambda module, law=None: False)
    cold = impulse_metrics(designs, t_end=1.0)
    assert calls == ["compiled_metrics", "numpy_metrics"]
    for name, value in warm.values.items():
        np.testing.assert_allclose(value, cold.values[name], rtol=1e-12, err_msg=name)


def test_a_constants_count_the_warm_up_does_not_compile_is_not_taken_as_compiled(paths_taken):
    # a polynomial of degree 6 packs 14 constants; the law's sizes are those of its models
    model = biqs.Polynomial(2.0, 100.0, damping=(1.0,), elastic=(0.0, 1200.0) + (0.0,) * 4 + (1e5,))
    assert model.packed_constants.shape[1] == 14 not in model.law.sizes
    impulse_metrics({"k1": np.array([1200.0]), "k6": np.array([1e5])}, t_end=1.0,
                    isolator="polynomial")
    assert paths_taken == ["numpy_metrics"]


@pytest.mark.parametrize("model", [
    biqs.BIQS(biqs.Params()), biqs.BIQS(biqs.Params(), form="taylor"),
    biqs.SMD.equivalent(biqs.Params()), biqs.QZS(), biqs.GeometricDamping(),
    biqs.Polynomial(2.0, 100.0, damping=(1.0,), elastic=(0.0, 1200.0)),
    biqs.Polynomial(2.0, 100.0, damping=(1.0, 0.0, 3.0), elastic=(0.0, 1200.0, 0.0, 1e5))],
    ids=["exact", "taylor", "smd", "qzs", "geometric-damping", "linear", "duffing"])
def test_the_warm_up_compiles_the_count_each_built_in_model_packs(model):
    assert model.packed_constants.shape[1] in model.law.sizes


def test_a_polynomial_padded_to_a_compiled_count_keeps_its_force():
    short = biqs.Polynomial(2.0, 100.0, damping=(1.0, 0.5), elastic=(0.0, 1200.0, 0.0, 1e5))
    u, du = np.linspace(-0.05, 0.05, 11), np.linspace(-1.0, 1.0, 11)
    expected = (1.0 + 0.5 * u) * du + 1200.0 * u + 1e5 * u**3
    np.testing.assert_allclose(short.force(u, du), expected, rtol=1e-15, atol=1e-12)
    assert short.packed_constants.shape[1] == 10


@pytest.mark.parametrize("backend", ["numpy", "compiled"])
def test_bad_steps_are_refused_alike(backend):
    designs = {"k": np.array([1200.0])}
    with pytest.raises(biqs.ParameterError, match="too large for the RK4 step") as e:
        impulse_metrics(designs, dt=0.5, t_end=10.0, backend=backend)
    assert e.value.field == "dt"
    with pytest.raises(biqs.ParameterError, match="must not exceed t_end") as e:
        impulse_metrics(designs, dt=0.2, t_end=0.1, backend=backend)
    with pytest.raises(biqs.ParameterError, match="dt") as e:
        impulse_metrics(designs, dt=-0.1, backend=backend)
    with pytest.raises(biqs.ParameterError, match="t_end must be finite"):
        impulse_metrics(designs, t_end=float("nan"), backend=backend)
    with pytest.raises(biqs.ParameterError, match="impulse must be finite"):
        impulse_metrics(designs, impulse=float("inf"), backend=backend)


def test_the_backends_have_one_vocabulary():
    with pytest.raises(biqs.ParameterError, match="backend must be one of auto, numpy, compiled"):
        impulse_metrics({"k": np.array([1200.0])}, backend="numba")
    with pytest.raises(biqs.ParameterError, match="impulse_on must be 'm1' or 'm2'"):
        impulse_metrics({"k": np.array([1200.0])}, impulse_on="m3")


def test_the_kernel_module_follows_the_numba_policy():
    assert "biqs.solvers.time.rk4_kernel" in _jit.KERNEL_MODULES
    assert rk4_kernel.COMPILE_SECONDS > 0
    for law in (biqs.models.biqs.EXACT_LAW, biqs.models.polynomial.POLYNOMIAL_LAW, None):
        rk4_kernel.warm(law)
    assert rk4_kernel.rk4_kernel(biqs.models.biqs.EXACT_LAW) is \
        rk4_kernel.rk4_kernel(biqs.models.biqs.EXACT_LAW)


_CLOSURE_DIGEST = """
import hashlib
from numba.core.serialize import dumps
from biqs.models.biqs import EXACT_LAW
from biqs.solvers.time.rk4_kernel import rk4_kernel
kernel = rk4_kernel(EXACT_LAW)
cells = tuple(c.cell_contents for c in kernel.py_func.__closure__)
print(hashlib.sha256(dumps(cells)).hexdigest())
"""


def test_the_kernels_disk_cache_key_is_the_same_in_every_process():
    """numba keys a closure's cached code on its pickled cells: a compiled function among
    them pickles with a new identity per process, and the kernel would compile every time."""
    digests = {subprocess.run([sys.executable, "-c", _CLOSURE_DIGEST], capture_output=True,
                              text=True, check=True).stdout for _ in range(2)}
    assert len(digests) == 1
    assert len(hashlib.sha256().hexdigest()) == len(digests.pop().strip())
