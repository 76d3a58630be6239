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
# # 1. Perceptrons
#
# The building block of a neural network is a neuron; the perceptron is the original,
# "old-school" one (MIT 6.S094, lecture 1, 5:48-13:02). It takes binary inputs
# $x_1, x_2, \dots$, weighs them, adds a bias and compares with a threshold:
#
# $$\text{output} = \begin{cases} 1 & \text{if } w \cdot x + b > 0 \\ 0 & \text{otherwise} \end{cases}$$
#
# In this notebook: the NAND gate as a perceptron, circuits of NAND gates, the perceptron
# learning rule (and the function it cannot learn), and why a smooth activation is what
# makes learning work. The code is in `tinyrl/nn/perceptron.py`; open it next to this page.

# %%
import os

FAST = os.environ.get("TINYRL_FAST") == "1"  # set by the test suite: smaller budgets

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.nn import Perceptron, half_adder, nand_perceptron, truth_table, xor_circuit

# %% [markdown]
# ## A perceptron weighs the evidence
#
# The lecture's first slide has three binary inputs with weights 0.7, 0.6 and 1.4. With a
# bias of -1 (our choice: a threshold of 1), the input that carries weight 1.4 fires the
# neuron on its own; the other two only together (0.7 + 0.6 = 1.3 > 1).

# %%
neuron = Perceptron(weights=[0.7, 0.6, 1.4], bias=-1.0)
X3 = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1]])  # (5, 3)
for x, out in zip(X3, neuron.predict(X3)):
    print(x, "->", out)

# %% [markdown]
# ## The NAND gate: weights -2, -2 and bias 3
#
# "If we put the weights of -2 on each of the inputs and a bias of 3 on the neuron", the
# weighted sum $z = -2x_1 - 2x_2 + 3$ is 3, 1, 1 and -1 on the four inputs: positive except
# when both inputs are 1. That is NAND ("not and"), a *universal* gate: every logical
# function, so every computer, can be built out of NAND gates alone.

# %%
nand = nand_perceptron()
X, nand_table = truth_table("NAND")  # X (4, 2): all inputs
z = nand.weighted_sum(X)  # (4,) w . x + b
print(" x1 x2 |  z | output | NAND(x1, x2)")
for (x1, x2), zi, out, truth in zip(X, z, nand.predict(X), nand_table):
    print(f"  {x1}  {x2} | {zi:2.0f} |   {out}    |   {truth}")

# %% [markdown]
# ## Circuits of NAND gates
#
# Because NAND is universal we can wire perceptrons into any logic. XOR needs four NANDs:
# with $n = \text{NAND}(a, b)$, $\text{XOR}(a, b) = \text{NAND}(\text{NAND}(a, n), \text{NAND}(b, n))$.
# A **half adder** adds two bits: the sum bit is XOR, the carry bit is AND $=$ NAND of $n$ with
# itself. Every gate in `xor_circuit` and `half_adder` (`tinyrl/nn/perceptron.py`) is the
# *same* NAND perceptron; a circuit of them is just composition.

# %%
xor = xor_circuit(X)
total, carry = half_adder(X)
print(" a b | XOR | carry sum  (a + b in binary)")
for (a, b), x_out, c, s in zip(X, xor, carry, total):
    print(f" {a} {b} |  {x_out}  |   {c}    {s}")

# %% [markdown]
# ## The perceptron learning rule
#
# A circuit of NANDs has to be designed by hand; a neuron can *learn* its weights from
# examples. The perceptron rule (Rosenblatt) looks at one example at a time and nudges the
# weights towards the right answer:
#
# $$w \leftarrow w + \eta\,(y - \hat y)\,x, \qquad b \leftarrow b + \eta\,(y - \hat y)$$
#
# It changes nothing when the prediction $\hat y$ is right. If the two classes can be
# separated by a line, it stops making mistakes after finitely many updates. XOR cannot be
# separated by one line (the points (0,1) and (1,0) must be on one side, (0,0) and (1,1) on
# the other), so the rule never settles. `Perceptron.fit` stops at the first epoch without
# a mistake.

# %%
epochs = 20 if FAST else 50
mistakes = {}
for gate in ("NAND", "OR", "XOR"):
    X_gate, y_gate = truth_table(gate)
    learner = Perceptron(weights=[0.0, 0.0], bias=0.0)
    result = learner.fit(X_gate, y_gate, epochs=epochs, lr=1.0)
    mistakes[gate] = result.errors  # mistakes per epoch
    print(
        f"{gate:4s}: converged={result.converged} after {result.epochs} epochs, "
        f"w={learner.weights}, b={learner.bias}: outputs {learner.predict(X_gate)}, target {y_gate}"
    )

fig, ax = plt.subplots(figsize=(7, 3))
for gate, errors in mistakes.items():
    ax.plot(np.arange(1, len(errors) + 1), errors, marker="o", ms=3, label=gate)
ax.set(
    xlabel="epoch (one pass over the 4 inputs)",
    ylabel="mistakes in the epoch",
    title="Perceptron learning rule: NAND and OR converge, XOR never does",
)
ax.legend()
plt.show()

# %% [markdown]
# **What you should see:** OR reaches 0 mistakes in its 4th epoch and NAND in its 6th (and
# training stops there). XOR never does: from the 3rd epoch on it gets all four inputs wrong
# in every one of the 50 epochs, and it ends with w = (-1, 0), b = 1. One perceptron cannot
# represent XOR; a *layer* of them (like the NAND circuit above) can, but this rule trains a
# single neuron only. We need a way to train layers.

# %% [markdown]
# ## Step versus sigmoid: small changes in weights, small changes in output
#
# Learning means adjusting weights a little and seeing whether the output got closer to the
# truth. For a perceptron that does not work: a small change of a weight either changes
# nothing or flips the output from 0 to 1. Replacing the step by a smooth function, the
# sigmoid $\sigma(z) = 1 / (1 + e^{-z})$, makes the output change *gradually* with the weights
# and the bias, and that is what makes gradient-based learning (next notebook) possible.
#
# Below, the NAND neuron on input (1, 1) with its second weight $w_2$ swept from -2 to 0:
# $z = -2 + w_2 + 3 = 1 + w_2$ crosses 0 at $w_2 = -1$. The activations are `tinyrl.nn.Step`
# and `tinyrl.nn.Sigmoid` (`tinyrl/nn/activations.py`).

# %%
from tinyrl.nn import Sigmoid, Step

z_axis = np.linspace(-6.0, 6.0, 401)[:, None]  # (401, 1) weighted inputs
w2 = np.linspace(-2.0, 0.0, 401)  # (401,) candidate weights
z_sweep = (-2.0 * 1 + w2 * 1 + 3.0)[:, None]  # (401, 1): z for input (1, 1)
fig, axes = plt.subplots(1, 2, figsize=(10, 3.2))
for activation, style in ((Step(), "-"), (Sigmoid(), "--")):
    name = type(activation).__name__.lower()
    axes[0].plot(z_axis[:, 0], activation.forward(z_axis)[:, 0], style, label=name)
    axes[1].plot(w2, activation.forward(z_sweep)[:, 0], style, label=name)
axes[0].set(xlabel="weighted input z = w . x + b", ylabel="output", title="Activation functions")
axes[1].set(
    xlabel="weight $w_2$ of the NAND neuron (input (1, 1))",
    ylabel="output",
    title="Output as one weight changes",
)
axes[1].axvspan(-1.05, -0.95, color="0.85", label="a change of 0.1")
for ax in axes:
    ax.legend()
plt.show()

step, sigmoid = Step(), Sigmoid()
for w in (-1.05, -0.95):
    zz = np.array([[1.0 + w]])
    print(
        f"w2 = {w:+.2f}: step -> {step.forward(zz)[0, 0]:.0f}, sigmoid -> {sigmoid.forward(zz)[0, 0]:.3f}"
    )

# %% [markdown]
# **What you should see:** on the right, moving $w_2$ by 0.1 across -1 flips the step output
# from 0 to 1 (a jump, no hint beforehand), while the sigmoid output moves from 0.488 to 0.512.
# With a sigmoid the output is a differentiable function of every weight, so we can ask "in
# which direction should each weight move?" and answer it with a derivative. That is
# backpropagation, the topic of notebook 2.
#
# **Try it:** change the bias of the NAND neuron to 1 and rerun the truth table: which gate
# is it now?
