"""Optimisers against torch.optim, step by step, and gradient clipping."""
import numpy as np
import pytest

from tinyrl.nn import MLP, optim

torch = pytest.importorskip("torch")


@pytest.mark.parametrize("ours, theirs", [
    (lambda: optim.SGD(lr=0.1), lambda p: torch.optim.SGD(p, lr=0.1)),
    (lambda: optim.SGD(lr=0.1, momentum=0.9), lambda p: torch.optim.SGD(p, lr=0.1, momentum=0.9)),
    (lambda: optim.SGD(lr=0.1, momentum=0.8, nesterov=True),
     lambda p: torch.optim.SGD(p, lr=0.1, momentum=0.8, nesterov=True)),
    (lambda: optim.RMSprop(lr=0.01, rho=0.9, eps=1e-8),
     lambda p: torch.optim.RMSprop(p, lr=0.01, alpha=0.9, eps=1e-8)),
    (lambda: optim.Adam(lr=0.01), lambda p: torch.optim.Adam(p, lr=0.01)),
])
def test_matches_torch_over_several_steps(ours, theirs):
    rng = np.random.default_rng(0)
    start = {"w": rng.normal(size=(3, 4)), "b": rng.normal(size=4)}
    params = {k: v.copy() for k, v in start.items()}
    tensors = {k: torch.tensor(v.copy(), requires_grad=True) for k, v in start.items()}
    opt, ref = ours(), theirs(list(tensors.values()))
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
    assert np.sqrt(sum((g ** 2).sum() for g in grads.values())) == pytest.approx(1.0)
    np.testing.assert_allclose(grads["a"], [0.6, 0.0])
    small = {"a": np.array([0.1])}
    optim.clip_grad_norm(small, 1.0)
    assert small["a"][0] == 0.1


def test_hyper_parameters_are_validated():
    with pytest.raises(ValueError, match="lr must be > 0; got -1"):
        optim.SGD(lr=-1)
    with pytest.raises(ValueError, match=r"momentum must be in \[0, 1\); got 1.5"):
        optim.SGD(lr=0.1, momentum=1.5)
    with pytest.raises(ValueError, match="nesterov=True needs momentum > 0"):
        optim.SGD(lr=0.1, nesterov=True)
    with pytest.raises(ValueError, match="beta2"):
        optim.Adam(beta2=1.0)
