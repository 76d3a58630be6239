"""Optimisers against torch.optim, step by step, and gradient clipping."""

import numpy as np
import pytest

from tinyrl.nn import MLP, optim

# PyTorch is a reference for these checks only; it is in the benchmarks' extra, not the tests'
TORCH_ONLY = 'torch: only a reference for this check (pip install ".[bench]")'


def test_closed_form_first_steps_without_torch():
    g = np.array([2.0, -0.5])

    def run(opt, steps):
        p = {"w": np.zeros(2)}
        for _ in range(steps):
            opt.step(p, {"w": g})
        return p["w"]

    # Momentum with a constant gradient: v1 = -lr g, v2 = -(1 + mu) lr g, w2 = -(2 + mu) lr g.
    np.testing.assert_allclose(run(optim.SGD(lr=0.1, momentum=0.5), 2), -(2.5 * 0.1) * g)
    # Nesterov's first step looks ahead: w1 = mu v1 - lr g = -(1 + mu) lr g.
    np.testing.assert_allclose(
        run(optim.SGD(lr=0.1, momentum=0.5, nesterov=True), 1), -1.5 * 0.1 * g
    )
    # Adam's bias-corrected first step is lr * sign(g), whatever the gradient's size.
    np.testing.assert_allclose(run(optim.Adam(lr=0.01, eps=1e-12), 1), -0.01 * np.sign(g))
    # RMSprop's first step: s = (1 - rho) g^2, so the step is lr / sqrt(1 - rho) * sign(g).
    np.testing.assert_allclose(
        run(optim.RMSprop(lr=0.01, rho=0.9, eps=1e-12), 1), -0.01 / np.sqrt(0.1) * np.sign(g)
    )


@pytest.mark.parametrize(
    "ours, theirs",
    [
        (lambda: optim.SGD(lr=0.1), lambda torch, p: torch.optim.SGD(p, lr=0.1)),
        (
            lambda: optim.SGD(lr=0.1, momentum=0.9),
            lambda torch, p: torch.optim.SGD(p, lr=0.1, momentum=0.9),
        ),
        (
            lambda: optim.SGD(lr=0.1, momentum=0.8, nesterov=True),
            lambda torch, p: torch.optim.SGD(p, lr=0.1, momentum=0.8, nesterov=True),
        ),
        (
            lambda: optim.RMSprop(lr=0.01, rho=0.9, eps=1e-8),
            lambda torch, p: torch.optim.RMSprop(p, lr=0.01, alpha=0.9, eps=1e-8),
        ),
        (lambda: optim.Adam(lr=0.01), lambda torch, p: torch.optim.Adam(p, lr=0.01)),
    ],
)
def test_matches_torch_over_several_steps(ours, theirs):
    torch = pytest.importorskip("torch", reason=TORCH_ONLY)
    rng = np.random.default_rng(0)
    start = {"w": rng.normal(size=(3, 4)), "b": rng.normal(size=4)}
    params = {k: v.copy() for k, v in start.items()}
    tensors = {k: torch.tensor(v.copy(), requires_grad=True) for k, v in start.items()}
    opt, ref = ours(), theirs(torch, list(tensors.values()))
    for _ in range(6):
        grads = {k: rng.normal(size=v.shape) for k, v in start.items()}
        opt.step(params, grads)
        for k, t in tensors.items():
            t.grad = torch.tensor(grads[k])
        ref.step()
    for k in start:
        np.testing.assert_allclose(params[k], tensors[k].detach().numpy(), rtol=1e-10, atol=1e-12)
        assert not np.allclose(params[k], start[k])


def test_updates_in_place_the_networks_own_arrays():
    net = MLP([2, 3, 1], seed=0)
    W = net.parameters()["dense0.W"]
    before = W.copy()
    net.forward(np.ones((4, 2)))
    net.backward(np.ones((4, 1)))
    optim.Adam(lr=0.1).step(net.parameters(), net.gradients())
    assert net.parameters()["dense0.W"] is W and not np.array_equal(W, before)


def test_clip_grad_norm():
    grads = {"a": np.array([3.0, 0.0]), "b": np.array([[4.0]])}
    assert optim.clip_grad_norm(grads, 1.0) == pytest.approx(5.0)
    assert np.sqrt(sum((g**2).sum() for g in grads.values())) == pytest.approx(1.0)
    np.testing.assert_allclose(grads["a"], [0.6, 0.0])
    small = {"a": np.array([0.1])}
    optim.clip_grad_norm(small, 1.0)
    assert small["a"][0] == 0.1


def test_hyper_parameters_are_validated():
    with pytest.raises(ValueError, match=r"^lr: expected a number > 0, got -1.0$"):
        optim.SGD(lr=-1)
    with pytest.raises(ValueError, match=r"^momentum: expected a number in \[0, 1\), got 1.5$"):
        optim.SGD(lr=0.1, momentum=1.5)
    with pytest.raises(
        ValueError,
        match=r"^momentum: expected a number in \(0, 1\) when "
        r"nesterov=True, got 0.0$",
    ):
        optim.SGD(lr=0.1, nesterov=True)
    with pytest.raises(ValueError, match=r"^beta2: expected a number in \[0, 1\), got 1.0$"):
        optim.Adam(beta2=1.0)
    with pytest.raises(TypeError, match=r"^lr: expected a number > 0, got bool True$"):
        optim.RMSprop(lr=True)
    with pytest.raises(TypeError, match=r"^eps: expected a number > 0, got str '1e-8'$"):
        optim.Adam(eps="1e-8")
    with pytest.raises(ValueError, match=r"^max_norm: expected a number > 0, got 0.0$"):
        optim.clip_grad_norm({"w": np.ones(2)}, 0)
