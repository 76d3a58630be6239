"""Exercise 04, MDPs: the Bellman backup, value iteration, policy evaluation, policy iteration.

The student's functions take the model as arrays in the lecture's notation (seed 004):
``T`` of shape (S, A, S) with ``T[s, a, s'] = T(s, a, s')``, ``R`` of shape (S, A, S), a
discount ``gamma`` and a bool mask ``terminal`` of shape (S,). A terminal state has value 0
and is never bootstrapped from; its rows of ``T`` and ``R`` mean nothing, and the grader
fills them with random numbers so that code which forgets the mask shows it. The
references are :mod:`tinyrl.mdp`'s solvers on a :class:`~tinyrl.mdp.TabularMDP` built from
the same arrays (the model makes terminal states absorb with reward 0).

Graded on random MDPs (:func:`tinyrl.mdp.random_mdp`, discount 0.3 to 0.7) and on the
lecture's 4x3 room (:class:`tinyrl.envs.GridWorld`) with a random living reward and a
discount of 0.8 to 0.99: every case has gamma < 1, so that forgetting it shows (the
notebook's check cells add the published gamma = 1 utilities of the room).
"""

import numpy as np

from tinyrl.envs import GridWorld
from tinyrl.grading.spec import Check, Exercise, Mistake
from tinyrl.mdp import (
    TabularMDP,
    bellman_backup,
    policy_evaluation,
    policy_iteration,
    random_mdp,
    value_iteration,
)

TOL = 1e-6  # values agree to this; the solvers converge far below it


# -- inputs --------------------------------------------------------------------------------
def _random_model(rng):
    """(T, R, gamma, terminal) of a random MDP whose terminal rows are noise.

    Two successors per (s, a) and a large reward for entering one terminal state (a large
    penalty for the other) make the optimal policy depend on the values of the next states,
    and a discount well below 1 makes it depend on gamma: a backup that forgets either picks
    other actions, not only other values.
    """
    S, A = int(rng.integers(12, 20)), int(rng.integers(3, 5))
    T = random_mdp(S, A, seed=int(rng.integers(2**31)), n_successors=2).transitions  # (S, A, S)
    R = rng.uniform(-0.3, 0.3, size=(S, A, S))  # R(s, a, s')
    terminal = np.zeros(S, dtype=bool)
    goal, pit = rng.choice(S, size=2, replace=False)
    terminal[[goal, pit]] = True
    R[:, :, goal] += rng.uniform(1.0, 3.0)
    R[:, :, pit] -= rng.uniform(1.0, 3.0)
    return T, R, float(rng.uniform(0.3, 0.7)), terminal


def _room_model(rng):
    """(T, R, gamma, terminal) of the 4x3 room with a random negative living reward, a
    discount in [0.8, 0.99] and noise in the terminal rows (the model's absorb)."""
    mdp = GridWorld(layout="4x3", living_reward=-float(rng.uniform(0.02, 0.5))).mdp()
    T, R, terminal = mdp.transitions.copy(), mdp.rewards.copy(), mdp.terminal
    S, A = len(terminal), T.shape[1]
    T[terminal] = rng.dirichlet(np.ones(S), size=(int(terminal.sum()), A))  # (n_term, A, S)
    R[terminal] = rng.uniform(-1.0, 1.0, size=(int(terminal.sum()), A, S))
    return T, R, float(rng.uniform(0.8, 0.99)), terminal


def backup_inputs(rng):
    T, R, gamma, terminal = _random_model(rng)
    V = np.where(terminal, 0.0, rng.normal(size=len(terminal)))  # (S,), 0 when terminal
    return T, R, V, gamma, terminal


def evaluation_inputs(rng):
    T, R, gamma, terminal = _random_model(rng)
    return T, R, rng.integers(0, T.shape[1], size=T.shape[0]), gamma, terminal


def value_iteration_inputs(rng):
    return (*_random_model(rng), 1e-10, 2000)  # tol, max_iterations: stop divergence


def room_inputs(rng):
    return (*_room_model(rng), 1e-10, 2000)


def policy_iteration_inputs(rng):
    return _random_model(rng)


# -- references: tinyrl.mdp ----------------------------------------------------------------
def _model(T, R, gamma, terminal):
    return TabularMDP(T, R, terminal=terminal, discount=gamma)


def _policy_out(solution, terminal):
    """(V, policy) with policy -1 at terminal states, where any action is right."""
    return solution.V, np.where(terminal, -1, solution.policy)


def ref_backup(T, R, V, gamma, terminal):
    return bellman_backup(_model(T, R, gamma, terminal), V, gamma)


def ref_value_iteration(T, R, gamma, terminal, tol=1e-10, max_iterations=2000):
    solution = value_iteration(
        _model(T, R, gamma, terminal), gamma, tol=1e-12, criterion="sup", in_place=False
    )
    return _policy_out(solution, terminal)


def ref_policy_evaluation(T, R, policy, gamma, terminal):
    return policy_evaluation(_model(T, R, gamma, terminal), policy, gamma, method="exact").V


def ref_policy_iteration(T, R, gamma, terminal):
    return _policy_out(
        policy_iteration(_model(T, R, gamma, terminal), gamma, evaluation="exact"), terminal
    )


def _same_values(V, V_exp):
    """None when V equals V_exp within TOL (or 1e-9 relative: a diverging mistake's huge
    values), else why not. A known mistake may diverge: where V_exp is not finite, V must
    not be finite either (the reference always is)."""
    if not np.issubdtype(V.dtype, np.number):
        return "should be finite numbers"
    finite = np.isfinite(V_exp)
    if not np.array_equal(np.isfinite(V), finite):
        return "should be finite numbers"
    if not np.allclose(V[finite], V_exp[finite], rtol=1e-9, atol=TOL):
        return "has the right shape but wrong values"
    return None


def values_and_policy(output, expected):
    """Compare ``(V, policy)``: V within TOL, the policy equal on non-terminal states."""
    if not isinstance(output, (tuple, list)) or len(output) != 2:
        return "the output should be a tuple (V, policy)"
    V, policy = (np.asarray(x) for x in output)
    V_exp, policy_exp = (np.asarray(x) for x in expected)
    for name, got, want in (("V", V, V_exp), ("policy", policy, policy_exp)):
        if got.shape != want.shape:
            return f"{name} has shape {got.shape}; expected shape {want.shape}"
    reason = _same_values(V, V_exp)
    if reason:
        return f"V {reason}"
    if not np.all(np.isfinite(V_exp)):
        return None  # a diverging mistake: no policy to speak of
    live = policy_exp >= 0
    whole = (
        np.issubdtype(policy.dtype, np.number)
        and np.all(np.isfinite(policy))
        and np.all(policy == np.round(policy))
    )  # 2.0 is action 2 too
    if not whole:
        return f"policy should hold whole-number actions (got dtype {policy.dtype})"
    if np.any(policy[live] != policy_exp[live]):
        return (
            f"V is right but the policy is not greedy in it in "
            f"{int(np.sum(policy[live] != policy_exp[live]))} non-terminal states"
        )
    return None


def values(output, expected):
    V = np.asarray(output)
    if V.shape != np.shape(expected):
        return f"the output has shape {V.shape}; expected shape {np.shape(expected)}"
    reason = _same_values(V, np.asarray(expected))
    return f"the output {reason}" if reason else None


# -- known mistakes ------------------------------------------------------------------------
# Each mistake is written once, as the action values Q (or the policy's values V_pi) it
# computes; the solvers are then the solution's solvers built on the mistaken part, as a
# student's notebook builds policy iteration on its own policy_evaluation and q_values.
def _q(T, R, V, gamma, terminal, *, mask=True, weighted=True):
    """Q(s, a) = sum_s' T(s, a, s') [R(s, a, s') + gamma V(s')], optionally ignoring the
    terminal mask or adding up R(s, a, .) without the weights T(s, a, .)."""
    V_next = np.where(terminal, 0.0, V) if mask else V
    if weighted:
        Q = np.einsum("sat,sat->sa", T, R + gamma * V_next)  # (S, A)
    else:
        Q = R.sum(axis=2) + gamma * np.einsum("sat,t->sa", T, V_next)
    return np.where(terminal[:, None], 0.0, Q) if mask else Q


def _q_of(kind):
    """Q(T, R, V, gamma, terminal) as computed with mistake ``kind`` (None: correctly)."""

    def q(T, R, V, gamma, terminal):
        g = {"no_discount": 1.0, "reward_only": 0.0}.get(kind, gamma)
        return _q(
            T,
            R,
            V,
            g,
            terminal,
            mask=kind != "bootstrap_terminal",
            weighted=kind != "reward_not_weighted",
        )

    return q


def _backup_of(kind):
    q = _q_of(kind)

    def backup(T, R, V, gamma, terminal):
        Q = q(T, R, V, gamma, terminal)
        return Q.sum(axis=1) if kind == "sum_over_actions" else Q.max(axis=1)

    return backup


def _value_iteration_of(kind):
    """The solution's value iteration with mistake ``kind`` in its backup; "one_sweep"
    returns after the first backup (a return indented into the loop)."""
    q, backup = _q_of(kind), _backup_of(kind)

    def value_iteration_(T, R, gamma, terminal, tol=1e-10, max_iterations=2000):
        V = np.zeros(T.shape[0])
        with np.errstate(all="ignore"):  # a diverging mistake overflows
            for _ in range(max_iterations):
                V_new = backup(T, R, V, gamma, terminal)
                converged = np.max(np.abs(V_new - V)) < tol
                V = V_new
                if converged or kind == "one_sweep":
                    break
            return V, np.where(terminal, -1, q(T, R, V, gamma, terminal).argmax(axis=1))

    return value_iteration_


def _policy_evaluation_of(kind, zero_after=False):
    """The solution's exact policy evaluation, (I - gamma T_pi) V = r_pi, with mistake
    ``kind``; ``zero_after``: the terminal mask applied to V only after solving."""

    def policy_evaluation_(T, R, policy, gamma, terminal):
        states = np.arange(len(terminal))
        T_pi, R_pi = T[states, policy], R[states, policy]  # (S, S) each
        r_pi = R_pi.sum(axis=1) if kind == "reward_not_weighted" else np.sum(T_pi * R_pi, 1)
        g = {"no_discount": 1.0, "reward_only": 0.0}.get(kind, gamma)
        if kind != "bootstrap_terminal":
            T_pi = np.where(terminal[None, :] | terminal[:, None], 0.0, T_pi)
            r_pi = np.where(terminal, 0.0, r_pi)
        V = np.linalg.solve(np.eye(len(terminal)) - g * T_pi, r_pi)
        return np.where(terminal, 0.0, V) if zero_after else V

    return policy_evaluation_


def _policy_iteration_of(
    evaluation_kind=None, improvement_kind=None, *, once=False, re_evaluate=False, zero_after=False
):
    """The solution's policy iteration, with a mistake in its evaluation (``zero_after`` as
    for :func:`_policy_evaluation_of`), in its improvement step (the Q of the greedy
    policy), or ``once``: it returns after the first improvement (with V of the old
    policy, or ``re_evaluate``d for the new one)."""
    evaluate = _policy_evaluation_of(evaluation_kind, zero_after)
    q = _q_of(improvement_kind)

    def policy_iteration_(T, R, gamma, terminal):
        policy = np.zeros(T.shape[0], dtype=int)
        with np.errstate(all="ignore"):
            for _ in range(1000):
                V = evaluate(T, R, policy, gamma, terminal)
                Q = q(T, R, V, gamma, terminal)  # (S, A)
                keep = Q[np.arange(len(policy)), policy] >= Q.max(axis=1) - 1e-12
                improved = np.where(keep, policy, Q.argmax(axis=1))
                if once:
                    policy = improved
                    V = evaluate(T, R, policy, gamma, terminal) if re_evaluate else V
                    break
                if np.array_equal(improved, policy):
                    break
                policy = improved
        return V, np.where(terminal, -1, policy)

    return policy_iteration_


def _mistaken_solvers(kind):
    """(value iteration, policy evaluation, policy iteration) with mistake ``kind``."""
    return (
        _value_iteration_of(kind),
        _policy_evaluation_of(kind),
        _policy_iteration_of(kind, kind),
    )


MESSAGES = {
    "sum_over_actions": "your backup adds up the actions' values; the Bellman optimality "
    "backup takes the max over actions a",
    "bootstrap_terminal": "your values bootstrap from terminal states: a terminal state has "
    "value 0 (the episode is over), whatever its rows of T and R say",
    "no_discount": "your backup ignores the discount: the target is R(s,a,s') + gamma V(s')",
    "reward_only": "your backup uses only the reward of the next state, not its value: the "
    "target is R(s,a,s') + gamma V(s')",
    "reward_not_weighted": "your expected reward adds up R(s, a, s') over every s' without "
    "weighting it by T(s, a, s'): the reward of taking a in s is "
    "sum_s' T(s, a, s') R(s, a, s')",
    "one_sweep": "your value iteration returns after the first backup (is the return "
    "inside the loop?): repeat the backup until no value changes by more "
    "than tol",
    "one_improvement": "your policy iteration returns after the first improvement (is the "
    "return inside the loop?): evaluate and improve again until the "
    "policy no longer changes",
}
Q_KINDS = ("bootstrap_terminal", "no_discount", "reward_only", "reward_not_weighted")


def _mistake(kind, impl, *also):
    return (Mistake(kind, MESSAGES[kind], impl, also=also),)


def _backup_mistakes():
    return sum((_mistake(k, _backup_of(k)) for k in ("sum_over_actions", *Q_KINDS)), ())


def _value_iteration_mistakes():
    kinds = ("sum_over_actions", *Q_KINDS, "one_sweep")
    return sum((_mistake(k, _value_iteration_of(k)) for k in kinds), ())


def _evaluation_mistakes():
    found = _mistake(
        "bootstrap_terminal",
        _policy_evaluation_of("bootstrap_terminal"),
        _policy_evaluation_of("bootstrap_terminal", zero_after=True),
    )
    for kind in Q_KINDS[1:]:
        found += _mistake(kind, _policy_evaluation_of(kind))
    return found


def _policy_iteration_mistakes():
    """A mistake in the evaluation, in the improvement's Q, or in both (when the student's
    evaluation is built on the same q_values), and the early return."""
    found = _mistake(
        "bootstrap_terminal",
        _policy_iteration_of("bootstrap_terminal"),
        _policy_iteration_of("bootstrap_terminal", zero_after=True),
    )
    for kind in Q_KINDS[1:]:
        found += _mistake(
            kind,
            _policy_iteration_of(kind),
            _policy_iteration_of(None, kind),
            _policy_iteration_of(kind, kind),
        )
    return found + _mistake(
        "one_improvement",
        _policy_iteration_of(once=True),
        _policy_iteration_of(once=True, re_evaluate=True),
    )


EXERCISE = Exercise(
    id="04",
    title="MDPs: Bellman backup, value iteration, policy evaluation, policy iteration",
    references=("tinyrl.mdp",),
    # GridWorld.mdp() builds the model; the solvers of tinyrl.mdp stay out of the sandbox
    allowed=("tinyrl.envs", "tinyrl.mdp.model", "tinyrl.mdp.sparse"),
    checks=(
        Check(
            "bellman_backup",
            "bellman_backup",
            2,
            backup_inputs,
            ref_backup,
            description="one sweep of V(s) = max_a sum_s' T [R + gamma V(s')] on random MDPs",
            compare=values,
            mistakes=_backup_mistakes(),
        ),
        Check(
            "value_iteration",
            "value_iteration",
            2,
            value_iteration_inputs,
            ref_value_iteration,
            description="V* and a greedy policy of random MDPs (gamma < 1)",
            compare=values_and_policy,
            mistakes=_value_iteration_mistakes(),
        ),
        Check(
            "value_iteration_room",
            "value_iteration",
            2,
            room_inputs,
            ref_value_iteration,
            description="V* and the optimal policy of the 4x3 room (gamma 0.8 to 0.99)",
            compare=values_and_policy,
            mistakes=_value_iteration_mistakes(),
        ),
        Check(
            "policy_evaluation",
            "policy_evaluation",
            2,
            evaluation_inputs,
            ref_policy_evaluation,
            description="V of a fixed policy on random MDPs",
            compare=values,
            mistakes=_evaluation_mistakes(),
        ),
        Check(
            "policy_iteration",
            "policy_iteration",
            2,
            policy_iteration_inputs,
            ref_policy_iteration,
            cases=4,
            description="V* and a greedy policy of random MDPs by policy iteration",
            compare=values_and_policy,
            mistakes=_policy_iteration_mistakes(),
        ),
    ),
)
