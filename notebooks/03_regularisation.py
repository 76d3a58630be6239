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
# # 3. Overfitting and regularisation
#
# A network with many parameters can fit the *noise* of its training set: training error
# keeps falling while the error on new data stops falling or rises. That is **overfitting**
# (GameDev Academy, "A Guide to Improving Deep Learning's Performance"): "If we see that our
# training loss is very small, but our validation set loss is still high, this is an
# indication of overfitting." The cure is **regularisation**; this notebook tries the
# three of the tutorial on the same network and data:
#
# - **dropout**: zero each hidden unit with probability $p = 0.5$ at training time
#   (inverted dropout: scale the survivors by $1/(1-p)$, so nothing changes at test time);
# - **$\ell_2$** (weight decay): $C = E + \lambda \sum_k w_k^2$, prefers many small weights;
# - **$\ell_1$** (weight sparsity): $C = E + \lambda \sum_k |w_k|$, prefers many weights that are exactly 0.
#
# Code: `tinyrl/nn/dropout.py`, the `l1`/`l2` arguments of `Dense` in `tinyrl/nn/layers.py`
# (penalty and gradient next to each other), `tinyrl/nn/network.py`.

# %%
import os

FAST = os.environ.get("TINYRL_FAST") == "1"  # set by the test suite: smaller budgets

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.nn import MLP, Dropout, load_digits, optim
from tinyrl.nn.data import train_val_test_split
from tinyrl.plot import moving_average, weight_images

# %% [markdown]
# ## A network that overfits
#
# Few images and many parameters: 200 training images, a 64-100-10 network (7,510
# parameters, more than 37 per image), trained for a long time. 500 other images are the
# validation set; the network never trains on them. From here on the output layer is linear
# and the loss is softmax **cross-entropy** (`losses.cross_entropy`), whose validation
# loss shows overfitting more clearly than the squared error of notebook 2.

# %%
X, y = load_digits()
split = train_val_test_split(X, y, val=500, test=0, seed=0)
X_train, y_train = split.train[0][:200], split.train[1][:200]  # (200, 64): few images
X_val, y_val = split.val  # (500, 64)
epochs = 10 if FAST else 200


def train(**regulariser):
    """A fresh 64-100-10 sigmoid network trained with SGD; returns (net, history)."""
    net = MLP([64, 100, 10], activation="sigmoid", seed=0, **regulariser)
    history = net.fit(
        X_train,
        y_train,
        epochs=epochs,
        batch_size=10,
        optimizer=optim.SGD(lr=0.5),
        loss="cross_entropy",
        validation_data=(X_val, y_val),
        seed=0,
    )
    return net, history


runs = {"no regularisation": train()}

# %%
net, history = runs["no regularisation"]
epoch_axis = np.arange(1, epochs + 1)
best = int(np.argmin(history.val_loss))
fig, axes = plt.subplots(1, 3, figsize=(15, 3.2))
axes[0].plot(epoch_axis, history.train_loss, label="training")
axes[0].plot(epoch_axis, history.val_loss, label="validation")
axes[0].set(xlabel="epoch", ylabel="cross-entropy", title="Loss (log scale)", yscale="log")
axes[1].plot(epoch_axis, history.val_loss, color="tab:orange", label="validation")
axes[1].set_ylim(0.9 * history.val_loss[best], 1.5 * history.val_loss[best])
axes[1].set(xlabel="epoch", ylabel="cross-entropy", title="Validation loss, zoomed in")
axes[2].plot(epoch_axis, history.train_accuracy, label="training")
axes[2].plot(epoch_axis, history.val_accuracy, label="validation")
axes[2].set(xlabel="epoch", ylabel="accuracy", title="Accuracy")
for ax in axes[:2]:
    ax.axvline(best + 1, color="0.6", ls=":", label=f"lowest validation loss (epoch {best + 1})")
for ax in axes:
    ax.legend()
plt.show()

# %% [markdown]
# **What you should see:** the training loss falls steadily towards 0 and training accuracy
# reaches 100%: the network has memorised the 200 images. The validation loss falls for a
# few dozen epochs, then creeps *up* while the training loss keeps falling by orders of
# magnitude (zoomed in, middle): the network is now fitting noise. Validation accuracy
# stalls several points below 100%. Stopping at the
# dotted line ("early stopping") is the simplest cure; the others follow.

# %% [markdown]
# ## Dropout
#
# In training mode `Dropout(p)` zeroes each unit with probability $p$ and scales the
# survivors by $1/(1-p)$; the same mask zeroes their gradients in the backward pass. In
# evaluation mode (`net.eval()`, and always in `net.predict`) it does nothing, and thanks to
# the scaling nothing else needs to change. `MLP(..., dropout=0.5)` puts one after the
# hidden layer (the tutorial's $p = 0.5$).

# %%
drop = Dropout(0.5, seed=0)
h = np.ones((2, 8))  # a batch of hidden activations
print("training:\n", drop.forward(h))
drop.training = False
print("evaluation:\n", drop.forward(h))

# %% [markdown]
# ## $\ell_2$ and $\ell_1$ penalties
#
# Both add $\lambda R(W)$ to the cost $C = E + \lambda R(W)$ (biases are not penalised),
# and so their gradient to every weight's gradient, which is one line each in
# `Dense.backward`:
#
# | | $R(W)$ | added to $\partial C / \partial w$ | effect of a gradient step |
# |---|---|---|---|
# | $\ell_2$ | $\frac12 \sum_k w_k^2$ | $\lambda w$ | shrinks every weight by the same *factor* (weight decay) |
# | $\ell_1$ | $\sum_k \lvert w_k \rvert$ | $\lambda\, \text{sign}(w)$ | moves every weight towards 0 by the same *amount*: small ones end at 0 |
#
# We train the same network with each of the three regularisers.

# %%
runs["dropout p=0.5"] = train(dropout=0.5)
runs["L2, lambda=0.002"] = train(l2=0.002)
runs["L1, lambda=0.0005"] = train(l1=0.0005)

# %%
fig, axes = plt.subplots(1, 3, figsize=(15, 3.4))
for name, (net, history) in runs.items():
    (line,) = axes[0].plot(epoch_axis, history.train_loss, label=name)
    axes[1].plot(
        epoch_axis, moving_average(history.val_loss, 10), color=line.get_color(), label=name
    )
    axes[2].plot(
        epoch_axis, moving_average(history.val_accuracy, 10), color=line.get_color(), label=name
    )
axes[0].set(xlabel="epoch", ylabel="cross-entropy", title="Training loss", yscale="log")
lowest = min(min(history.val_loss) for net, history in runs.values())
axes[1].set_ylim(0.9 * lowest, 1.6 * lowest)
axes[1].set(
    xlabel="epoch",
    ylabel="cross-entropy (moving average of 10)",
    title="Validation loss (zoomed in)",
)
axes[2].set(xlabel="epoch", ylabel="accuracy (moving average of 10)", title="Validation accuracy")
axes[2].set_ylim(0.8, 1.0)
axes[0].legend()
fig.tight_layout()
plt.show()

print(f"{'':20s} {'train loss':>10s} {'val loss':>9s} {'gap':>6s} {'best val acc':>12s}")
for name, (net, history) in runs.items():
    gap = history.val_loss[-1] - history.train_loss[-1]
    print(
        f"{name:20s} {history.train_loss[-1]:10.4f} {history.val_loss[-1]:9.4f} {gap:6.3f} "
        f"{max(history.val_accuracy):12.1%}"
    )

# %% [markdown]
# **What you should see:** every regulariser keeps the *training* loss higher (left):
# each makes memorising harder. $\ell_2$ and $\ell_1$ shrink the gap between validation and
# training loss the most (see the table), but here mostly by raising the training loss:
# their validation loss is no lower than without regularisation. Dropout lowers the
# validation loss and gives the best validation accuracy. On this small, clean data set
# the differences in validation accuracy are a point or two: regularisation matters more
# the larger the network is compared with its data, and the strengths $\lambda$ and $p$
# are hyper-parameters to tune on the validation set (try 10 times larger and smaller).

# %% [markdown]
# ## What the penalties do to the weights

# %%
fig, axes = plt.subplots(1, len(runs), figsize=(15, 3), sharex=True, sharey=True)
for ax, (name, (net, history)) in zip(axes, runs.items()):
    W = net.parameters()["dense0.W"].ravel()  # (64 * 100,)
    near_zero = np.mean(np.abs(W) < 0.01)
    ax.hist(W, bins=np.linspace(-1.5, 1.5, 61), color="tab:blue")
    ax.set(
        title=f"{name}\n{near_zero:.0%} of |w| < 0.01, rms {np.sqrt(np.mean(W**2)):.2f}",
        xlabel="first-layer weight w",
        yscale="log",
    )
axes[0].set_ylabel("number of weights")
plt.show()

# %% [markdown]
# **What you should see:** $\ell_2$ narrows the distribution (a smaller rms, no large
# weights) but keeps its smooth bell shape; $\ell_1$ piles most weights up at 0 (the
# spike in the middle: **sparsity**) and keeps a few large ones; dropout does not shrink the
# weights (here they even grow: it regularises the activations, not the weights).
#
# Drawn as images (one tile per hidden unit, same colour scale for all), $\ell_1$'s
# sparsity is visible: most pixels of most units are white (weight 0), a unit looks at a few
# pixels only. It works as a feature selector.

# %%
fig, axes = plt.subplots(1, 2, figsize=(12, 5.5))
for ax, name in zip(axes, ("no regularisation", "L1, lambda=0.0005")):
    weight_images(runs[name][0].parameters()["dense0.W"], scale="global", ax=ax, title=name)
plt.show()

# %% [markdown]
# **Try it:** set `epochs` to the epoch of the lowest validation loss and retrain without
# regularisation (early stopping); or use all 1297 remaining training images instead of 200
# and see how much of the overfitting disappears on its own.
