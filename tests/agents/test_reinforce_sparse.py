"""The sparse first layer equals tinyrl.nn's Dense on frame differences (up to float sums)."""

import numpy as np

from tinyrl.agents import REINFORCE
from tinyrl.agents.reinforce_sparse import is_sparse, sparse_backward, sparse_forward
from tinyrl.envs import Box, Discrete, VectorPong
from tinyrl.nn import Dense


def _frame_differences(n=64, steps=30):
    envs = VectorPong(n, frame_shape=(40, 40), frame_difference=True)
    envs.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(steps):
        obs, *_ = envs.step(rng.integers(3, size=n))
    return obs.reshape(n, -1).astype(np.float64)


def test_sparse_forward_and_backward_equal_dense():
    X = _frame_differences()
    X[0] = 0.0  # a row with no nonzero pixel
    assert is_sparse(X) and X.any()
    layer = Dense(1600, 20, seed=0)
    Z, cache = sparse_forward(layer, X)
    assert np.allclose(Z, layer.forward(X), atol=1e-12)
    delta = np.random.default_rng(1).normal(size=Z.shape)
    layer.backward(delta, input_grad=False)
    dW, db = layer.dW.copy(), layer.db.copy()
    sparse_backward(layer, delta, cache)
    assert np.allclose(layer.dW, dW, atol=1e-12) and np.allclose(layer.db, db)
    assert not is_sparse(np.ones((3, 10)))


def test_agent_updates_the_same_with_and_without_the_sparse_layer():
    X = _frame_differences(8).reshape(8, 40, 40)
    agents = [
        REINFORCE(Box(-1, 1, shape=(40, 40)), Discrete(3), batch_moves=8, dtype=np.float64,
                  sparse_input=sparse, seed=0)
        for sparse in (True, False)
    ]  # fmt: skip
    a, r = np.arange(8) % 3, np.where(np.arange(8) % 2, 1.0, -1.0)
    no = np.zeros(8, bool)
    for agent in agents:
        assert np.allclose(agent.probabilities(X), agents[1].probabilities(X))
        agent.observe_batch(X, a, r, X, no, no)
    assert agents[0].updates == agents[1].updates == 1
    for k, p in agents[0].policy.parameters().items():
        assert np.allclose(p, agents[1].policy.parameters()[k], atol=1e-10), k
