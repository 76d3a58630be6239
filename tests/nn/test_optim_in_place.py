"""The optimisers' in-place fast path against the plain update rules of ``optim``, bit for
bit; pinned results; dtypes; allocations; subnormal state."""

import tracemalloc

import numpy as np
import pytest

from tinyrl.nn import optim


def plain_run(rule, theta, grads, lr, **h):
    """``theta`` and the rule's state after the plain rule took each gradient in turn."""
    a, b = np.zeros_like(theta), np.zeros_like(theta)  # velocity / first, second moments
    for t, g in enumerate(grads, start=1):
        if rule == "sgd":
            theta = optim.sgd_update(theta, g, lr)
        elif rule == "momentum":
            theta, a = optim.momentum_update(theta, g, a, lr, h["mu"])
        elif rule == "nesterov":
            theta, a = optim.nesterov_update(theta, g, a, lr, h["mu"])
        elif rule == "rmsprop":
            theta, a = optim.rmsprop_update(theta, g, a, lr, h["rho"], h["eps"])
        else:
            theta, a, b = optim.adam_update(theta, g, a, b, t, lr, h["beta1"], h["beta2"], h["eps"])
    return theta, {"sgd": [], "adam": [a, b]}.get(rule, [a])


CASES = [
    ("sgd", lambda: optim.SGD(lr=0.1), {}),
    ("momentum", lambda: optim.SGD(lr=0.1, momentum=0.9), {"mu": 0.9}),
    ("nesterov", lambda: optim.SGD(lr=0.1, momentum=0.8, nesterov=True), {"mu": 0.8}),
    ("rmsprop", lambda: optim.RMSprop(lr=0.01, rho=0.9, eps=1e-8), {"rho": 0.9, "eps": 1e-8}),
    (
        "adam",
        lambda: optim.Adam(lr=0.01, beta1=0.8, beta2=0.99, eps=1e-8),
        {"beta1": 0.8, "beta2": 0.99, "eps": 1e-8},
    ),
    ("adam", lambda: optim.Adam(lr=3e-4), {"beta1": 0.9, "beta2": 0.999, "eps": 1e-8}),
]
IDS = [c[0] for c in CASES[:-1]] + ["adam-defaults"]


def run(make, dtype, steps=20, seed=3):
    rng = np.random.default_rng(seed)
    start = {"W": rng.normal(size=(5, 7)).astype(dtype), "b": rng.normal(size=7).astype(dtype)}
    grads = [
        {k: rng.normal(size=v.shape).astype(dtype) for k, v in start.items()} for _ in range(steps)
    ]
    params = {k: v.copy() for k, v in start.items()}
    opt = make()
    for g in grads:
        opt.step(params, g)
    return start, grads, params, opt


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("rule, make, h", CASES, ids=IDS)
def test_the_fast_path_equals_the_plain_rule_bit_for_bit(rule, make, h, dtype):
    start, grads, params, opt = run(make, dtype, steps=300)
    for k in start:
        theta, state = plain_run(rule, start[k], [g[k] for g in grads], opt.lr, **h)
        np.testing.assert_array_equal(params[k], theta)
        for fast, plain in zip(opt.state.get(k, {}).values(), state, strict=True):
            np.testing.assert_array_equal(fast, plain)
        assert params[k].dtype == dtype and not np.allclose(params[k], start[k])


# Three steps from w = (0.5, -1.5) with gradients (1, -2), (0.25, 3), (-4, 0.5): the results
# of the optimisers before the plain rules were written out (commit e7afe1e), to the last bit.
PINNED = {
    "sgd": ["0x1.8cccccccccccdp-1", "-0x1.a666666666667p+0"],
    "momentum": ["0x1.29ba5e353f7cfp-1", "-0x1.93f7ced916874p+0"],
    "nesterov": ["0x1.ba43fe5c91d15p-1", "-0x1.bb4a2339c0ebfp+0"],
    "rmsprop": ["0x1.f6e7e5de07c7fp-2", "-0x1.7fef77abff301p+0"],
    "adam": ["0x1.f315301db0844p-2", "-0x1.7f07b74e77ef8p+0"],
    "adam-defaults": ["0x1.ff941965c972ep-2", "-0x1.7ff6aa11025a6p+0"],
}


@pytest.mark.parametrize(
    "case, make", [(i, c[1]) for i, c in zip(IDS, CASES, strict=True)], ids=IDS
)
def test_results_are_pinned_to_the_last_bit(case, make):
    params = {"w": np.array([0.5, -1.5])}
    opt = make()
    for g in ([1.0, -2.0], [0.25, 3.0], [-4.0, 0.5]):
        opt.step(params, {"w": np.array(g)})
    assert [float(x).hex() for x in params["w"]] == PINNED[case]


def test_the_plain_rules_leave_their_inputs_alone():
    theta, g, m, v = np.ones(3), np.full(3, 2.0), np.full(3, 0.1), np.full(3, 0.2)
    copies = [a.copy() for a in (theta, g, m, v)]
    optim.sgd_update(theta, g, 0.1)
    optim.momentum_update(theta, g, m, 0.1, 0.9)
    optim.nesterov_update(theta, g, m, 0.1, 0.9)
    optim.rmsprop_update(theta, g, v, 0.1, 0.9, 1e-8)
    optim.adam_update(theta, g, m, v, 3, 0.1, 0.9, 0.999, 1e-8)
    for a, b in zip((theta, g, m, v), copies, strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("rule, make, h", CASES, ids=IDS)
def test_float32_parameters_and_state_stay_float32(rule, make, h):
    start, grads, params, opt = run(make, np.float32)
    for k in start:
        assert params[k].dtype == np.float32
        assert all(s.dtype == np.float32 for s in opt.state.get(k, {}).values())
        expected, _ = plain_run(
            rule, start[k].astype(np.float64), [g[k].astype(np.float64) for g in grads], opt.lr, **h
        )
        np.testing.assert_allclose(params[k], expected, rtol=1e-4, atol=1e-5)


@pytest.mark.parametrize("rule, make, h", CASES, ids=IDS)
def test_a_step_after_the_first_allocates_no_parameter_sized_array(rule, make, h):
    rng = np.random.default_rng(0)
    params = {"W": rng.normal(size=(256, 256))}  # 512 KB per array
    grads = {"W": rng.normal(size=(256, 256))}
    opt = make()
    opt.step(params, grads)  # creates state and scratch
    tracemalloc.start()
    try:
        opt.step(params, grads)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < params["W"].nbytes // 8, f"a step allocated {peak} bytes at its peak"


def test_repr_shows_hyper_parameters_only():
    opt = optim.Adam(lr=0.01)
    opt.step({"w": np.ones(2)}, {"w": np.ones(2)})
    assert repr(opt) == "Adam(lr=0.01, beta1=0.9, beta2=0.999, eps=1e-08)"


@pytest.mark.parametrize("rule, make, h", CASES[1:-1], ids=IDS[1:-1])  # states that decay
def test_state_without_gradient_decays_to_zero_not_to_subnormals(rule, make, h):
    params = {"w": np.ones(4, dtype=np.float32)}
    opt = make()
    opt.step(params, {"w": np.full(4, 1e-3, dtype=np.float32)})
    subnormal_steps = 0
    for _ in range(9000):  # a dead unit: zero gradient
        opt.step(params, {"w": np.zeros(4, dtype=np.float32)})
        state = np.concatenate(list(opt.state["w"].values()))
        subnormal_steps += np.any((state != 0) & (np.abs(state) < np.finfo(np.float32).tiny))
    assert subnormal_steps == 0
    assert all(a.dtype == np.float32 and not a.any() for a in opt.state["w"].values())
    assert np.all(np.isfinite(params["w"]))
