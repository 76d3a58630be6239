"""Loss values and gradients against PyTorch's (a standard library's) and the lecture's formula."""

import numpy as np
import pytest

from tinyrl.nn import losses

rng = np.random.default_rng(0)
Z = rng.normal(size=(8, 5)) * 3
LABELS = rng.integers(0, 5, 8)

# PyTorch is a reference for these checks only; it is in the benchmarks' extra, not the tests'
TORCH_ONLY = 'torch: only a reference for this check (pip install ".[bench]")'


def test_quadratic_is_the_lectures_half_squared_error():
    a, y = np.array([[0.2, 0.9]]), np.array([[0.0, 1.0]])
    assert losses.quadratic.value(a, y) == pytest.approx(0.5 * (0.2**2 + 0.1**2))
    np.testing.assert_allclose(losses.quadratic.gradient(a, y), [[0.2, -0.1]])


def test_classification_losses_take_labels_or_one_hot_rows():
    one_hot = np.eye(5)[LABELS]
    assert losses.cross_entropy(Z, LABELS) == losses.cross_entropy(Z, one_hot)
    with pytest.raises(
        ValueError,
        match=r"^labels: expected labels in \[0, 5\) \(one per "
        r"output unit\), got values from 0 to 5$",
    ):
        losses.cross_entropy(Z, np.array([0, 5, 1, 2, 3, 4, 0, 1]))
    with pytest.raises(
        ValueError,
        match=r"^y_true: expected shape \(8, 5\) like y_pred for loss "
        r"'huber', got shape \(8,\)$",
    ):
        losses.huber(Z, LABELS)
    with pytest.raises(
        ValueError,
        match=r"^y_true: expected shape \(8, 5\) like y_pred \(or "
        r"integer labels of shape \(batch,\)\) for loss "
        r"'cross_entropy', got shape \(8, 4\)$",
    ):
        losses.cross_entropy(Z, Z[:, :4])
    with pytest.raises(
        ValueError,
        match=r"^y_pred: expected an array of shape \(batch, n_out\), "
        r"got shape \(5,\)$",
    ):
        losses.quadratic(Z[0], Z[0])


def test_cross_entropy_is_stable_for_huge_logits():
    z = np.array([[1000.0, 0.0], [-1000.0, 0.0]])
    value, grad = losses.cross_entropy.value_and_gradient(z, np.array([1, 1]))
    assert value == pytest.approx(500.0)  # -(0 - 1000) / 2 for the first row
    assert np.all(np.isfinite(grad))
    assert np.isfinite(losses.binary_cross_entropy(z, np.ones((2, 2))))


def _torch_reference(name, z, y):
    """Value and gradient from PyTorch, with tinyrl's reduction (sum over units, batch mean)."""
    torch = pytest.importorskip("torch", reason=TORCH_ONLY)
    F = torch.nn.functional
    n = len(z)
    fn = {
        "cross_entropy": lambda z, y: F.cross_entropy(z, y),
        "binary_cross_entropy": lambda z, y: (
            F.binary_cross_entropy_with_logits(z, y, reduction="sum") / n
        ),
        "huber": lambda z, y: F.huber_loss(z, y, reduction="sum", delta=1.0) / n,
        "huber2.5": lambda z, y: F.huber_loss(z, y, reduction="sum", delta=2.5) / n,
        "quadratic": lambda z, y: F.mse_loss(z, y, reduction="sum") / (2 * n),
    }[name]
    zt = torch.tensor(z, requires_grad=True)
    value = fn(zt, torch.tensor(y))
    value.backward()
    return value.item(), zt.grad.numpy()


@pytest.mark.parametrize(
    "name, ours, target",
    [
        ("cross_entropy", losses.cross_entropy, LABELS),
        ("binary_cross_entropy", losses.binary_cross_entropy, rng.random((8, 5))),
        ("huber", losses.huber, rng.normal(size=(8, 5))),
        ("huber2.5", losses.Huber(delta=2.5), rng.normal(size=(8, 5))),
        ("quadratic", losses.quadratic, rng.normal(size=(8, 5))),
    ],
)
def test_losses_match_pytorch(name, ours, target):
    value, grad = ours.value_and_gradient(Z, target)
    ref_value, ref_grad = _torch_reference(name, Z, target)
    assert value == pytest.approx(ref_value, rel=1e-12)
    np.testing.assert_allclose(grad, ref_grad, rtol=1e-10, atol=1e-14)
    assert ours.value(Z, target) == value and np.array_equal(ours.gradient(Z, target), grad)


def test_get_by_name_and_errors():
    assert losses.get("quadratic") is losses.quadratic
    assert losses.get(losses.Huber).delta == 1.0
    with pytest.raises(
        ValueError,
        match=r"^loss: expected a losses.Loss or one of "
        r"'binary_cross_entropy', .*got str 'hinge'$",
    ):
        losses.get("hinge")
    with pytest.raises(ValueError, match=r"^delta: expected a number > 0, got 0.0$"):
        losses.Huber(delta=0)
