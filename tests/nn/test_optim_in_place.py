"""The in-place optimisers against the plain formulas, their dtype, and their allocations."""
import tracemalloc

import numpy as np
import pytest

from tinyrl.nn import optim


def reference_run(rule, w, grads, lr, **h):
    """The lecture's update rules, written out plainly (new arrays at every step)."""
    a, b = np.zeros_like(w), np.zeros_like(w)              # velocity / first, second moments
    for t, g in enumerate(grads, start=1):
        if rule == "momentum":                             # v <- mu v - lr g;  w <- w + v
            a = h["mu"] * a - lr * g
            w = w + a
        elif rule == "nesterov":                           # ... w <- w + mu v - lr g
            a = h["mu"] * a - lr * g
            w = w + h["mu"] * a - lr * g
        elif rule == "rmsprop":                            # s <- rho s + (1 - rho) g^2
            a = h["rho"] * a + (1 - h["rho"]) * g ** 2
            w = w - lr * g / (np.sqrt(a) + h["eps"])
        elif rule == "adam":                               # Kingma and Ba (2015), Algorithm 1
            a = h["b1"] * a + (1 - h["b1"]) * g
            b = h["b2"] * b + (1 - h["b2"]) * g ** 2
            m_hat, v_hat = a / (1 - h["b1"] ** t), b / (1 - h["b2"] ** t)
            w = w - lr * m_hat / (np.sqrt(v_hat) + h["eps"])
        else:                                              # plain SGD: w <- w - lr g
            w = w - lr * g
    return w


CASES = [
    ("sgd", lambda: optim.SGD(lr=0.1), {}),
    ("momentum", lambda: optim.SGD(lr=0.1, momentum=0.9), {"mu": 0.9}),
    ("nesterov", lambda: optim.SGD(lr=0.1, momentum=0.8, nesterov=True), {"mu": 0.8}),
    ("rmsprop", lambda: optim.RMSprop(lr=0.01, rho=0.9, eps=1e-8), {"rho": 0.9, "eps": 1e-8}),
    ("adam", lambda: optim.Adam(lr=0.01, beta1=0.8, beta2=0.99, eps=1e-8),
     {"b1": 0.8, "b2": 0.99, "eps": 1e-8}),
]


def run(make, dtype, steps=20):
    rng = np.random.default_rng(3)
    start = {"W": rng.normal(size=(5, 7)).astype(dtype), "b": rng.normal(size=7).astype(dtype)}
    grads = [{k: rng.normal(size=v.shape).astype(dtype) for k, v in start.items()}
             for _ in range(steps)]
    params = {k: v.copy() for k, v in start.items()}
    opt = make()
    for g in grads:
        opt.step(params, g)
    return start, grads, params, opt


@pytest.mark.parametrize("rule, make, h", CASES, ids=[c[0] for c in CASES])
def test_matches_the_plain_formula_in_float64(rule, make, h):
    start, grads, params, opt = run(make, np.float64)
    for k in start:
        expected = reference_run(rule, start[k], [g[k] for g in grads], opt.lr, **h)
        np.testing.assert_allclose(params[k], expected, rtol=1e-12, atol=1e-12)
        assert not np.allclose(params[k], start[k])


@pytest.mark.parametrize("rule, make, h", CASES, ids=[c[0] for c in CASES])
def test_float32_parameters_and_state_stay_float32(rule, make, h):
    start, grads, params, opt = run(make, np.float32)
    for k in start:
        assert params[k].dtype == np.float32
        assert all(s.dtype == np.float32 for s in opt.state.get(k, {}).values())
        expected = reference_run(rule, start[k].astype(np.float64),
                                 [g[k].astype(np.float64) for g in grads], opt.lr, **h)
        np.testing.assert_allclose(params[k], expected, rtol=1e-4, atol=1e-5)


@pytest.mark.parametrize("rule, make, h", CASES, ids=[c[0] for c in CASES])
def test_a_step_after_the_first_allocates_no_parameter_sized_array(rule, make, h):
    rng = np.random.default_rng(0)
    params = {"W": rng.normal(size=(256, 256))}             # 512 KB per array
    grads = {"W": rng.normal(size=(256, 256))}
    opt = make()
    opt.step(params, grads)                                # creates state and scratch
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


@pytest.mark.parametrize("rule, make, h", CASES[1:], ids=[c[0] for c in CASES[1:]])
def test_state_without_gradient_decays_to_zero_not_to_subnormals(rule, make, h):
    params = {"w": np.ones(4, dtype=np.float32)}
    opt = make()
    opt.step(params, {"w": np.full(4, 1e-3, dtype=np.float32)})
    subnormal_steps = 0
    for _ in range(9000):                                  # a dead unit: zero gradient
        opt.step(params, {"w": np.zeros(4, dtype=np.float32)})
        state = np.concatenate(list(opt.state["w"].values()))
        subnormal_steps += np.any((state != 0) & (np.abs(state) < np.finfo(np.float32).tiny))
    assert subnormal_steps == 0
    assert all(a.dtype == np.float32 and not a.any() for a in opt.state["w"].values())
    assert np.all(np.isfinite(params["w"]))
