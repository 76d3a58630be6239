# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 2. Backpropagation: a sigmoid network that reads digits
#
# The lecture's task (MIT 6.S094, lecture 1, 13:49-19:45): given an image of a handwritten
# digit, say which digit it is. The network has one input per pixel, a hidden layer of 15
# sigmoid neurons and 10 outputs, one per digit; it is trained on the **squared error** with
# **backpropagation** and gradient descent.
#
# The lecture uses MNIST (28 x 28 = 784 pixels, a 784-15-10 network). tinyrl ships the
# smaller UCI digits (8 x 8 = 64 pixels, 1797 images) so that this notebook runs offline, so
# here the network is **64-15-10**; if you have MNIST's IDX files in a folder `mnist/` next
# to this notebook, the same code trains the lecture's 784-15-10 network.
#
# Code: `tinyrl/nn/network.py` (the MLP), `tinyrl/nn/layers.py` (`Dense`: forward and
# backward side by side), `tinyrl/nn/activations.py`, `tinyrl/nn/losses.py`,
# `tinyrl/nn/optim.py`, `tinyrl/nn/gradient_check.py`.

# %%
import os
from pathlib import Path

FAST = os.environ.get("TINYRL_FAST") == "1"  # set by the test suite: smaller budgets

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.nn import MLP, gradcheck, load_digits, load_mnist, losses, optim
from tinyrl.nn.data import one_hot, train_val_test_split
from tinyrl.plot import digit_grid, misclassified_grid, weight_images

# %% [markdown]
# ## The data: images and their ground truth
#
# An image is a vector of pixel intensities (scaled to [0, 1]). Its ground truth
# $y(x)$ is a 10-dimensional vector with a 1 at the true digit and 0 elsewhere ("for a 6,
# only the 6th value is a 1").
#
# The images are cut into three sets: the network learns from the **training** set; we
# watch the **validation** set during training to choose settings (epochs, learning rate,
# optimiser); the **test** set is used once, at the end, to say how well the chosen network
# does on images nobody has looked at. (Choosing settings by the test set would make its
# estimate optimistic.)

# %%
mnist = Path("mnist")
if mnist.is_dir() and not FAST:
    X, y = load_mnist(mnist, kind="train")  # (60000, 784) in [0, 1]
    (X_train, y_train), (X_val, y_val) = (X[:50000], y[:50000]), (X[50000:], y[50000:])
    X_test, y_test = load_mnist(mnist, kind="test")  # (10000, 784)
    image_shape = (28, 28)
else:
    X, y = load_digits()  # (1797, 64), (1797,)
    split = train_val_test_split(X, y, val=300, test=397, seed=0)
    (X_train, y_train), (X_val, y_val), (X_test, y_test) = split.train, split.val, split.test
    image_shape = (8, 8)
n_in = X_train.shape[1]
print(
    f"{len(X_train)} training, {len(X_val)} validation and {len(X_test)} test images "
    f"of {n_in} pixels"
)
print(
    "ground truth y(x) of the first training image, a", y_train[0], ":", one_hot(y_train[:1], 10)[0]
)
digit_grid(
    X_train[:20],
    y_train[:20],
    image_shape=image_shape,
    n_cols=10,
    title="The first 20 training images and their labels",
)
plt.show()

# %% [markdown]
# ## The forward pass
#
# Each layer computes $a^l = \sigma(z^l)$ with $z^l = a^{l-1} W^l + b^l$ (a batch of inputs
# is a matrix with one row per image, so $x W$ rather than the lecture's $w \cdot x$). The
# output with the highest value is the network's answer. Before training the weights are
# random, and so are the answers.

# %%
net = MLP([n_in, 15, 10], activation="sigmoid", output_activation="sigmoid", seed=0)
print(net)
a = net.forward(X_train[:3])  # (3, 10)
print("outputs for the first 3 images:\n", a.round(2))
print("answers:", a.argmax(axis=1), " truth:", y_train[:3])

# %% [markdown]
# ## The loss: squared error
#
# $$C = \frac{1}{2n} \sum_x \lVert y(x) - a(x) \rVert^2$$
#
# summed over the 10 outputs and averaged over the $n$ images of a batch
# (`tinyrl.nn.losses.quadratic`). It is 0 only when every output is exactly its target.

# %%
Y3 = one_hot(y_train[:3], 10)
print("C on 3 images:", losses.quadratic.value(a, Y3))
print("by hand:      ", 0.5 * np.sum((Y3 - a) ** 2) / 3)

# %% [markdown]
# ## Backpropagation: the four equations
#
# With $\delta^l = \partial C / \partial z^l$ (one row per image), $\odot$ the elementwise
# product and $L$ the last layer:
#
# | | equation | where in tinyrl |
# |---|---|---|
# | BP1 | $\delta^L = \nabla_a C \odot \sigma'(z^L)$ | `losses.Quadratic` gives $\nabla_a C = (a - y)/n$; `Sigmoid.backward` multiplies by $\sigma'(z) = \sigma(z)(1 - \sigma(z))$ |
# | BP2 | $\delta^l = (\delta^{l+1} (W^{l+1})^T) \odot \sigma'(z^l)$ | `Dense.backward` returns $\delta W^T$, then `Sigmoid.backward` |
# | BP3 | $\partial C / \partial b^l = \sum_x \delta^l$ | `Dense.backward`: `db` |
# | BP4 | $\partial C / \partial W^l = (a^{l-1})^T \delta^l$ | `Dense.backward`: `dW` |
#
# `net.backward(dC/da)` runs them from the last layer to the first and leaves the gradients
# in `net.gradients()`. Below we check BP1 and BP4 for the output layer by hand.

# %%
a = net.forward(X_train[:3])
net.backward(losses.quadratic.gradient(a, Y3))
grads = net.gradients()
print({name: g.shape for name, g in grads.items()})
hidden = net.layers[1].forward(net.layers[0].forward(X_train[:3]))  # a^{L-1}, (3, 15)
delta_L = (a - Y3) / 3 * a * (1 - a)  # BP1, (3, 10)
print("BP4 by hand equals dense1.W's gradient:", np.allclose(hidden.T @ delta_L, grads["dense1.W"]))
print(
    "BP3 by hand equals dense1.b's gradient:", np.allclose(delta_L.sum(axis=0), grads["dense1.b"])
)

# %% [markdown]
# ## Gradient check
#
# Is the backward pass right? Compare every partial derivative with a finite difference
# $\frac{C(w + \epsilon) - C(w - \epsilon)}{2\epsilon}$ (`tinyrl.nn.gradcheck`). A relative
# error around 1e-7 or below means the four equations are implemented correctly; a bug
# typically gives 1e-2 or more.

# %%
errors = gradcheck(net, X_train[:5], one_hot(y_train[:5], 10), loss=losses.quadratic)
for name, error in errors.items():
    print(f"{name:9s} relative error {error:.1e}")

# %% [markdown]
# ## Stochastic gradient descent
#
# Training repeats: take a mini-batch of 10 images, backpropagate, move every weight a step
# against its gradient, $w \leftarrow w - \eta \, \partial C / \partial w$, with learning rate
# $\eta = 3$ (Nielsen's setting for this network). One pass over the training set is an
# epoch. The bar shows the progress; the validation set is measured after every epoch.

# %%
epochs = 3 if FAST else 30
net = MLP([n_in, 15, 10], activation="sigmoid", output_activation="sigmoid", seed=0)
history = net.fit(
    X_train,
    y_train,
    epochs=epochs,
    batch_size=10,
    optimizer=optim.SGD(lr=3.0),
    loss="quadratic",
    validation_data=(X_val, y_val),
    seed=0,
)
print(f"validation accuracy after {epochs} epochs: {history.val_accuracy[-1]:.1%}")

# %%
epoch_axis = np.arange(1, epochs + 1)
fig, axes = plt.subplots(1, 2, figsize=(10, 3.2))
axes[0].plot(epoch_axis, history.train_loss, label="training")
axes[0].plot(epoch_axis, history.val_loss, label="validation")
axes[0].set(xlabel="epoch", ylabel="squared error C", title="Loss")
axes[1].plot(epoch_axis, history.train_accuracy, label="training")
axes[1].plot(epoch_axis, history.val_accuracy, label="validation")
axes[1].set(xlabel="epoch", ylabel="accuracy", title="Accuracy")
for ax in axes:
    ax.legend()
plt.show()

# %% [markdown]
# **What you should see:** the loss falls quickly in the first five epochs (from 0.35 to
# about 0.07) and then slowly; the accuracy passes 90% in the third or fourth epoch and
# ends at 99% on the training images and 96.7% on the validation images. The validation
# curve stays within a few points of the training curve: 15 hidden units on 1100 images do
# not overfit much (notebook 3 makes a network that does).

# %% [markdown]
# ## One step size for every weight, or one each: SGD and RMSprop
#
# SGD moves every weight by $\eta$ times its gradient, so a weight whose gradient is always
# small (a rarely inked corner pixel) learns slowly, and one large $\eta$ must suit them all.
# **RMSprop** divides each weight's step by a running root-mean-square of *its own*
# gradients, $w \leftarrow w - \eta\, g / (\sqrt{\overline{g^2}} + \epsilon)$ with
# $\overline{g^2} \leftarrow \rho\, \overline{g^2} + (1 - \rho)\, g^2$
# (`tinyrl/nn/optim.py`): every weight moves about $\eta$ per step, whatever the scale of
# its gradient. Same network, five seeds each (initial weights and batch order):

# %%
seeds = range(1 if FAST else 5)
optimisers = {
    "SGD, eta = 3": lambda: optim.SGD(lr=3.0),
    "RMSprop, eta = 0.01": lambda: optim.RMSprop(lr=0.01),
}
val_curves = {}
for name, make_optimiser in optimisers.items():
    val_curves[name] = np.array(
        [
            MLP([n_in, 15, 10], activation="sigmoid", output_activation="sigmoid", seed=seed)
            .fit(
                X_train,
                y_train,
                epochs=epochs,
                batch_size=10,
                optimizer=make_optimiser(),
                loss="quadratic",
                validation_data=(X_val, y_val),
                seed=seed,
                verbose=0,
            )
            .val_accuracy
            for seed in seeds
        ]
    )  # (seeds, epochs)
fig, ax = plt.subplots(figsize=(8, 3.4))
for name, values in val_curves.items():
    q1, median, q3 = np.percentile(values, [25, 50, 75], axis=0)
    (line,) = ax.plot(epoch_axis, median, label=name)
    ax.fill_between(epoch_axis, q1, q3, color=line.get_color(), alpha=0.25, linewidth=0)
ax.set(
    xlabel="epoch",
    ylabel="validation accuracy",
    ylim=(0.8, 1.0),
    title=f"Median and inter-quartile range of {len(seeds)} seeds",
)
ax.grid(alpha=0.3)
ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1))
plt.show()
for name, values in val_curves.items():
    print(
        f"{name:20s} after 1 epoch {np.median(values[:, 0]):.1%}, after {epochs}: "
        f"{np.median(values[:, -1]):.1%}"
    )

# %% [markdown]
# **What you should see:** RMSprop starts faster: after one epoch its median validation
# accuracy is 74.7% against SGD's 56.7%, since every weight moves by about $\eta$ from the
# first step on, whatever the size of its gradient. From the fifth epoch on the two curves
# overlap, and both end near 96%. For this small network, SGD with a learning rate tuned by
# hand (Nielsen's 3) is as good in the end: RMSprop's gain here is the start, not the
# final accuracy.

# %% [markdown]
# ## The test set, once
#
# The settings are chosen; now, and only now, the test images. Expect a number within a
# point or so of the validation accuracy (96.7% here): a few hundred images measure an
# accuracy to about that precision.

# %%
print(f"test accuracy of the SGD network: {net.accuracy(X_test, y_test):.1%}")

# %% [markdown]
# ## What does it get wrong?

# %%
predictions = net.predict_classes(X_test)
misclassified_grid(X_test, y_test, predictions, image_shape=image_shape)
plt.show()

# %% [markdown]
# **What you should see:** 15 of the 397 test images (3.8%; caption: true digit / network's
# answer). Several are badly written or thick-stroked digits a person would hesitate over
# too; six are read as a 1, three of them 8s: thin, upright strokes are what 15 neurons on
# 8 x 8 pixels confuse most.

# %% [markdown]
# ## What did the hidden neurons learn?
#
# Column $j$ of the first weight matrix $W^1$ says how much each pixel pushes hidden neuron
# $j$; drawn as an image it shows the pattern the neuron responds to.

# %%
weight_images(net.parameters()["dense0.W"], image_shape=image_shape, n_cols=5)
plt.show()

# %% [markdown]
# **What you should see:** blobs and strokes rather than whole digits: red where ink
# raises the neuron's input, blue where it lowers it. Each neuron detects a piece of
# a digit; the output layer combines the pieces.
#
# **Try it:** train with 30 or 100 hidden units, or with $\eta = 0.5$ and $\eta = 30$; how
# do the curves change?
