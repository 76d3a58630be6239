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
# # 3. Overfitting, underfitting and regularisation
#
# A network with many parameters can fit the *noise* of its training set: training error
# keeps falling while the error on new data stops falling or rises. That is **overfitting**
# (GameDev Academy, "A Guide to Improving Deep Learning's Performance"): "If we see that our
# training loss is very small, but our validation set loss is still high, this is an
# indication of overfitting." The cures are **regularisation**; this notebook tries the
# three of the tutorial on one network and one data set:
#
# - **dropout**: zero each hidden unit with probability $p = 0.5$ at training time
#   (inverted dropout: scale the survivors by $1/(1-p)$, so nothing changes at test time);
# - **$\ell_2$** (weight decay): $C = E + \frac{\lambda}{2} \sum_k w_k^2$, prefers many small weights;
# - **$\ell_1$**: $C = E + \lambda \sum_k |w_k|$, pushes every weight towards 0 by the same
#   amount at each step (with plain gradient descent the small ones end up *near* 0, not at 0).
#
# Its opposite, **underfitting**, is a model too constrained to fit even its training data.
#
# Code: `tinyrl/nn/dropout.py`, the `l1`/`l2` arguments of `Dense` in `tinyrl/nn/layers.py`
# (penalty and gradient next to each other), `tinyrl/nn/network.py`.

# %%
import os

FAST = os.environ.get("TINYRL_FAST") == "1"  # set by the test suite: smaller budgets

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.nn import MLP, Dropout, Sequential, load_digits, optim
from tinyrl.nn.data import train_val_test_split
from tinyrl.plot import weight_images

# %% [markdown]
# ## Three data sets: train, validation, test
#
# The **training set** is what the network learns from; the **validation set** is what we
# look at to choose between settings (stop when, which regulariser, which $\lambda$); the
# **test set** is looked at once, at the very end, for an honest estimate of how well the
# chosen network does on new data. (Choosing by the test set would make it a second
# validation set, and its estimate optimistic.)
#
# Few images and many parameters: 200 training images and a 64-300-10 ReLU network (22,510
# parameters, more than 100 per image). The UCI digits are clean and easy, so to make
# memorising visible within minutes we also **flip 20% of the training labels** to a wrong
# digit, as real data sets have mislabelled examples. Validation and test labels stay right:
# a network that learns the digits, not the noise, does best on them. The output layer is
# linear and the loss is softmax **cross-entropy** (`losses.cross_entropy`).

# %%
X, y = load_digits()
split = train_val_test_split(X, y, val=400, test=400, seed=0)
X_train, y_train = split.train[0][:200], split.train[1][:200].copy()  # (200, 64): few images
noise_rng = np.random.default_rng(0)
flipped = noise_rng.random(len(y_train)) < 0.2  # (200,) bool
y_train[flipped] = (y_train[flipped] + noise_rng.integers(1, 10, flipped.sum())) % 10
X_val, y_val = split.val  # (400, 64), never trained on
X_test, y_test = split.test  # (400, 64), used once at the end
print(f"{flipped.sum()} of {len(y_train)} training labels flipped")

epochs = 3 if FAST else 150
seeds = range(1 if FAST else 5)  # each seed: other initial weights, batches, dropout masks


def train(seed, net=None, **regulariser):
    """A fresh 64-300-10 ReLU network (or `net`) trained with SGD; returns (net, history)."""
    if net is None:
        net = MLP([64, 300, 10], activation="relu", seed=seed, **regulariser)
    history = net.fit(
        X_train,
        y_train,
        epochs=epochs,
        batch_size=10,
        optimizer=optim.SGD(lr=0.1),
        loss="cross_entropy",
        validation_data=(X_val, y_val),
        seed=seed,
        verbose=0,
    )
    return net, history


def curves(runs, metric):
    """(seeds, epochs) array of one metric of a list of (net, history)."""
    return np.array([getattr(history, metric) for net, history in runs])


def band(ax, values, label, **style):
    """Median over seeds (a line) and inter-quartile range (a band) of (seeds, epochs) values."""
    x = np.arange(1, values.shape[1] + 1)
    q1, median, q3 = np.percentile(values, [25, 50, 75], axis=0)
    (line,) = ax.plot(x, median, label=label, **style)
    ax.fill_between(x, q1, q3, color=line.get_color(), alpha=0.25, linewidth=0)
    return line


runs = {"no regularisation": [train(seed) for seed in seeds]}

# %%
none = runs["no regularisation"]
val_loss = np.median(curves(none, "val_loss"), axis=0)
best = int(np.argmin(val_loss))
fig, axes = plt.subplots(1, 2, figsize=(12, 3.6))
band(axes[0], curves(none, "train_loss"), "training")
band(axes[0], curves(none, "val_loss"), "validation")
axes[0].set(xlabel="epoch", ylabel="cross-entropy", title="Loss (log scale)", yscale="log")
band(axes[1], curves(none, "train_accuracy"), "training")
band(axes[1], curves(none, "val_accuracy"), "validation")
axes[1].set(xlabel="epoch", ylabel="accuracy", title="Accuracy")
for ax in axes:
    ax.axvline(best + 1, color="0.6", ls=":", label=f"lowest validation loss (epoch {best + 1})")
    ax.grid(alpha=0.3)
axes[1].legend(loc="upper left", bbox_to_anchor=(1.02, 1))
fig.suptitle(
    f"64-300-10, 200 training images: median and inter-quartile range of {len(none)} seeds",
    y=1.03,
)
plt.show()
print(
    f"at the end: training accuracy {np.median(curves(none, 'train_accuracy')[:, -1]):.1%} "
    f"(so the flipped labels too), validation accuracy "
    f"{np.median(curves(none, 'val_accuracy')[:, -1]):.1%} "
    f"(best {np.median(curves(none, 'val_accuracy').max(axis=1)):.1%})"
)

# %% [markdown]
# **What you should see:** the training loss falls by a factor of about 60 in 150 epochs
# and training accuracy reaches 100%: the network has memorised the 200 images, the 37
# wrong labels included. The validation loss is lowest early (around epoch 16, the dotted
# line), then climbs back to about 1.0 while the training
# loss keeps falling. Validation accuracy peaks at about 85% in the first 20 epochs and
# settles near 76%: every wrong label learned costs a little on new images. The seeds agree
# closely (the bands are thin). Stopping at the dotted line ("early stopping") is the
# simplest cure; the others follow.

# %% [markdown]
# ## Dropout
#
# In training mode `Dropout(p)` zeroes each unit with probability $p$ and scales the
# survivors by $1/(1-p)$; the same mask zeroes their gradients in the backward pass. In
# evaluation mode (`net.eval()`, and always in `net.predict`) it does nothing, and thanks to
# the scaling nothing else needs to change. `MLP(..., dropout=0.5)` puts one after each
# *hidden* layer (the tutorial's $p = 0.5$), never after the output layer: see below.

# %%
drop = Dropout(0.5, seed=0)
h = np.ones((2, 8))  # a batch of hidden activations
print("training:\n", drop.forward(h))
drop.training = False
print("evaluation:\n", drop.forward(h))

# %% [markdown]
# ## $\ell_2$ and $\ell_1$ penalties
#
# Both add $\lambda R(W)$ to the cost, $C = E + \lambda R(W)$ (biases are not penalised),
# and so $\lambda\, \partial R / \partial w$ to every weight's gradient, one line each in
# `Dense.backward`:
#
# | | $R(W)$ | added to $\partial C / \partial w$ | effect of a gradient step $w \leftarrow w - \eta\, \partial C / \partial w$ |
# |---|---|---|---|
# | $\ell_2$ | $\frac12 \sum_k w_k^2$ | $\lambda w$ | shrinks every weight by the same *factor* $1 - \eta\lambda$ (weight decay) |
# | $\ell_1$ | $\sum_k \lvert w_k \rvert$ | $\lambda\, \text{sign}(w)$ | moves every weight towards 0 by the same *amount* $\eta\lambda$ |
#
# A step of $\ell_1$ does not stop at 0: a weight of $0.0003$ with $\eta\lambda = 0.0005$
# jumps to $-0.0002$, then back. So with (sub)gradient descent the small weights end up
# *near* 0, hopping around it, but not exactly 0 (methods that do reach exact zeros clip
# at 0, "proximal" steps; tinyrl's `Dense` does not). We train the same network with each
# regulariser, on the same seeds.

# %%
runs["dropout p=0.5"] = [train(seed, dropout=0.5) for seed in seeds]
runs["L2, lambda=0.01"] = [train(seed, l2=0.01) for seed in seeds]
runs["L1, lambda=0.001"] = [train(seed, l1=0.001) for seed in seeds]

# %%
fig, axes = plt.subplots(1, 3, figsize=(15, 3.6))
for name, group in runs.items():
    line = band(axes[0], curves(group, "train_loss"), name)
    band(axes[0], curves(group, "val_loss"), None, color=line.get_color(), ls="--")
    band(axes[1], curves(group, "val_loss") - curves(group, "train_loss"), name)
    band(axes[2], curves(group, "val_accuracy"), name)
axes[0].set(
    xlabel="epoch",
    ylabel="cross-entropy",
    yscale="log",
    title="Training (solid) and validation (dashed) loss",
)
axes[1].set(xlabel="epoch", ylabel="validation - training loss", title="The gap")
axes[2].set(xlabel="epoch", ylabel="accuracy", title="Validation accuracy")
for ax in axes:
    ax.grid(alpha=0.3)
axes[2].legend(loc="upper left", bbox_to_anchor=(1.02, 1))
fig.suptitle(f"Median and inter-quartile range of {len(seeds)} seeds", y=1.02)
plt.show()


def final(group, metric):
    return np.median(curves(group, metric)[:, -1])


print(f"medians over {len(seeds)} seeds, last epoch:")
print(
    f"{'':20s} {'train loss':>10s} {'val loss':>9s} {'gap':>6s} {'val acc':>8s} {'best val acc':>12s}"
)
for name, group in runs.items():
    gap = final(group, "val_loss") - final(group, "train_loss")
    best_acc = np.median(curves(group, "val_accuracy").max(axis=1))
    print(
        f"{name:20s} {final(group, 'train_loss'):10.4f} {final(group, 'val_loss'):9.4f} "
        f"{gap:6.3f} {final(group, 'val_accuracy'):8.1%} {best_acc:12.1%}"
    )

# %% [markdown]
# **What you should see:** every regulariser narrows the gap between validation and
# training loss (middle), but in different ways. $\ell_2$ ($\lambda = 0.01$) narrows it the
# most (0.24 against 1.01 at the end) and ends with the lowest validation loss (0.69 against
# 1.03) and the best final validation accuracy (82% against 76.5%): it keeps the training
# loss at about 0.44, so the network never memorises the flipped labels. Dropout lets the
# training loss fall almost as low as without regularisation, yet its validation loss
# rises more slowly (0.82) and it ends at 79%. $\ell_1$ at this strength narrows the gap
# (0.57) but ends no more accurate than no regularisation (76%). None of them beats the
# *best* epoch of the unregularised network by much (85.5% against 86-87.5%): on this task
# regularisation mostly keeps the network from getting worse with long training, as early
# stopping would.

# %% [markdown]
# ## Underfitting, and the bias-variance trade-off
#
# A regulariser that is too strong stops the network from fitting even its training data:
# training *and* validation loss stay high and close together. That is **underfitting**
# (high *bias*: the model is too constrained to express the digits). Too weak, and the
# network fits the noise of its particular 200 images (high *variance*: another 200 images
# would give another network). The best $\lambda$ is in between, and it is found on the
# validation set.

# %%
lambdas = [0.0003, 0.003, 0.01, 0.03, 0.1] if not FAST else [0.003, 0.1]
sweep = {lam: [train(seed, l2=lam) for seed in seeds] for lam in lambdas}
train_end = [final(group, "train_loss") for group in sweep.values()]
val_end = [final(group, "val_loss") for group in sweep.values()]
fig, ax = plt.subplots(figsize=(7, 3.6))
ax.plot(lambdas, train_end, "o-", label="training loss")
ax.plot(lambdas, val_end, "o-", label="validation loss")
ax.axhline(final(none, "val_loss"), color="0.5", ls=":", label="validation, no regularisation")
ax.set(
    xscale="log",
    xlabel="L2 strength lambda",
    ylabel="cross-entropy (last epoch, median)",
    title="Too weak: overfitting (variance); too strong: underfitting (bias)",
)
ax.grid(alpha=0.3)
ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1))
plt.show()
for lam, group in sweep.items():
    print(
        f"lambda {lam:<7g} train {final(group, 'train_loss'):.3f}  val {final(group, 'val_loss'):.3f}  "
        f"val acc {final(group, 'val_accuracy'):.1%}"
    )

# %% [markdown]
# **What you should see:** a U-shaped validation loss. At $\lambda = 0.0003$ the network
# overfits as before (training loss 0.03, validation 0.98: a large gap, high variance). The
# validation loss is lowest at $\lambda = 0.01$ (0.69). At $\lambda = 0.03$ the training loss
# (0.90) is already *above* the validation loss (0.84), which happens when the training
# labels are the noisy ones; at $\lambda = 0.1$ both are about 1.65 and validation accuracy
# falls to 56%: the network can no longer fit even the correct labels (underfitting, high
# bias). The gap alone does not pick $\lambda$: the smallest gap comes with the worst
# network. The validation loss does.

# %% [markdown]
# ## No dropout on the output layer
#
# Dropout goes on hidden layers only. A hidden unit is one feature among 300 that others can
# stand in for; an output unit *is* the answer for its digit. Dropping it at training time
# sets that digit's score to 0 whatever the input, so the loss punishes the network for
# something it did not do, and at test time (no dropout) the scores come from a network
# that never trained with all of them present. Below, the same dropout network with one
# more `Dropout(0.5)` after its output layer.


# %%
def with_output_dropout(seed):
    net = MLP([64, 300, 10], activation="relu", dropout=0.5, seed=seed)
    return Sequential([*net.layers, Dropout(0.5, seed=seed)])


runs_output = [train(seed, net=with_output_dropout(seed)) for seed in seeds]
fig, ax = plt.subplots(figsize=(7, 3.6))
band(ax, curves(runs["dropout p=0.5"], "val_accuracy"), "dropout on the hidden layer")
band(ax, curves(runs_output, "val_accuracy"), "... and on the output layer")
ax.set(xlabel="epoch", ylabel="validation accuracy", title=f"{len(seeds)} seeds, median and IQR")
ax.grid(alpha=0.3)
ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1))
plt.show()
print(
    f"validation accuracy at the end: {final(runs['dropout p=0.5'], 'val_accuracy'):.1%} "
    f"(hidden only), {final(runs_output, 'val_accuracy'):.1%} (also on the output)"
)

# %% [markdown]
# **What you should see:** here the extra dropout on the output does *not* hurt the final
# accuracy (80.8% against 79.2%; the curves overlap after epoch 20, within the seeds'
# spread) and only slows the first epochs. With 10 outputs and this much label noise, zeroed
# scores act as one more kind of noise. The reason to leave the output layer alone is not a
# lost point or two on one data set: a dropped output unit gives its digit a score of 0
# whatever the image, so in half of the training steps the loss of every image of that
# digit is computed on an answer the network did not give, and the scale correction
# $1/(1-p)$, which keeps hidden activations unbiased for the next layer, has no next layer
# to serve. Regularise what the network computes (its features), not what it answers.

# %% [markdown]
# ## What the penalties do to the weights

# %%
fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True, sharey=True)
for ax, (name, group) in zip(axes.flat, runs.items()):
    W = group[0][0].parameters()["dense0.W"].ravel()  # (64 * 300,), the first seed's net
    near_zero = np.mean(np.abs(W) < 0.01)
    exactly_zero = np.mean(W == 0)
    ax.hist(W, bins=np.linspace(-0.6, 0.6, 61), color="tab:blue")
    ax.set(
        title=f"{name}: {near_zero:.0%} of |w| < 0.01, {exactly_zero:.0%} exactly 0, "
        f"rms {np.sqrt(np.mean(W**2)):.3f}",
        yscale="log",
    )
    ax.title.set_fontsize(9)
for ax in axes[1]:
    ax.set_xlabel("first-layer weight w")
for ax in axes[:, 0]:
    ax.set_ylabel("number of weights")
fig.tight_layout()
plt.show()

W_l1 = runs["L1, lambda=0.001"][0][0].parameters()["dense0.W"].ravel()
small = W_l1[np.abs(W_l1) < 0.01]
fig, ax = plt.subplots(figsize=(7, 3))
ax.hist(small, bins=np.linspace(-0.01, 0.01, 81), color="tab:red")
ax.axvline(0.0, color="k", lw=0.8)
ax.set(
    xlabel="first-layer weight w (|w| < 0.01 only)",
    ylabel="number of weights",
    title=f"L1, zoomed in near 0: {np.sum(W_l1 == 0)} of {len(W_l1)} weights are exactly 0",
)
plt.show()
print("smallest |w| under L1:", np.abs(W_l1).min(), "; step size eta * lambda =", 0.1 * 0.001)

# %% [markdown]
# **What you should see:** without regularisation and with dropout the first-layer weights
# keep a broad bell shape (rms about 0.2, close to their random start). $\ell_2$ narrows the
# bell to rms 0.05 but keeps it smooth: many small weights, few large. $\ell_1$ makes a
# spike at 0 (81% of the weights below 0.01) with broad tails (rms 0.08): many weights near
# 0, a few large. Zoomed in, the spike has a width: most of those weights lie within a few
# thousandths of 0, none is exactly 0 (the smallest is about 2e-8). That is what a
# subgradient step does: it overshoots 0 by up to $\eta\lambda = 0.0001$ and comes back.
# A weight that is tiny but not 0 still costs a multiplication; to prune it, cut it off
# below a threshold (or use a proximal step that clips at 0).
#
# Drawn as images (one tile per hidden unit, same colour scale for all), $\ell_1$'s
# sparsity is visible: most pixels of most units are white (weight near 0), a unit looks
# at a few pixels only. It works as a feature selector.

# %%
fig, axes = plt.subplots(1, 2, figsize=(12, 5.5))
for ax, name in zip(axes, ("no regularisation", "L1, lambda=0.001")):
    W = runs[name][0][0].parameters()["dense0.W"][:, :30]  # the first 30 of 300 hidden units
    weight_images(W, scale="global", ax=ax, title=f"{name}: 30 hidden units")
plt.show()

# %% [markdown]
# ## The test set, once
#
# We chose the regulariser by the validation set. Only now do we look at the test set: for
# the network without regularisation and for the one with the lowest validation loss.

# %%
chosen = min(runs, key=lambda name: final(runs[name], "val_loss"))
for name in ("no regularisation", chosen):
    accuracies = [net.accuracy(X_test, y_test) for net, history in runs[name]]
    print(
        f"{name:20s} test accuracy {np.median(accuracies):.1%} (median of {len(accuracies)} seeds)"
    )

# %% [markdown]
# **What you should see:** the $\ell_2$ network, chosen on the validation set, is also
# better on the test set (about 81% against 76% without regularisation, medians of five
# seeds), so the choice carries over to images it was not made on. Validation and test
# accuracy agree to within about a point here; with a validation set of a few hundred
# images, expect differences of that size.
#
# **Try it:** set `epochs` to the epoch of the lowest validation loss and retrain without
# regularisation (early stopping); set the flipped fraction to 0, or use all 997 remaining
# training images instead of 200, and see how much of the overfitting disappears on its own.
