"""Exercise 04, MDPs: the Bellman backup, value iteration, policy evaluation, policy iteration.

The student's functions take the model as arrays in the lecture's notation (seed 004):
``T`` of shape (S, A, S) with ``T[s, a, s'] = T(s, a, s')``, ``R`` of shape (S, A, S), a
discount ``gamma`` and a bool mask ``terminal`` of shape (S,). A terminal state has value 0
and is never bootstrapped from; its rows of ``T`` and ``R`` mean nothing, and the grader
fills them with random numbers so that code which forgets the mask shows it. The
references are :mod:`tinyrl.mdp`'s solvers on a :class:`~tinyrl.mdp.TabularMDP` built from
the same arrays (the model makes terminal states absorb with reward 0).

Graded on random MDPs (:func:`tinyrl.mdp.random_mdp`, discount < 1 so that forgetting it
shows) and on the lecture's 4x3 room (:class:`tinyrl.envs.GridWorld`, discount 1).
"""
import numpy as np

from tinyrl.envs import GridWorld
from tinyrl.grading.spec import Check, Exercise, Mistake
from tinyrl.mdp import (TabularMDP, bellman_backup, policy_evaluation, policy_iteration,
                        random_mdp, value_iteration)

TOL = 1e-6                  # values agree to this; the solvers converge far below it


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
    R = rng.uniform(-0.3, 0.3, size=(S, A, S))                           # R(s, a, s')
    terminal = np.zeros(S, dtype=bool)
    goal, pit = rng.choice(S, size=2, replace=False)
    terminal[[goal, pit]] = True
    R[:, :, goal] += rng.uniform(1.0, 3.0)
    R[:, :, pit] -= rng.uniform(1.0, 3.0)
    return T, R, float(rng.uniform(0.3, 0.7)), terminal


def _room_model(rng):
    """(T, R, gamma = 1, terminal) of the 4x3 room with a random negative living reward."""
    mdp = GridWorld(layout="4x3", living_reward=-float(rng.uniform(0.02, 0.5))).mdp()
    return mdp.transitions, mdp.rewards, 1.0, mdp.terminal


def backup_inputs(rng):
    T, R, gamma, terminal = _random_model(rng)
    V = np.where(terminal, 0.0, rng.normal(size=len(terminal)))          # (S,), 0 when terminal
    return T, R, V, gamma, terminal


def evaluation_inputs(rng):
    T, R, gamma, terminal = _random_model(rng)
    return T, R, rng.integers(0, T.shape[1], size=T.shape[0]), gamma, terminal


def value_iteration_inputs(rng):
    return (*_random_model(rng), 1e-10, 2000)         # tol, max_iterations: stop divergence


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
    solution = value_iteration(_model(T, R, gamma, terminal), gamma, tol=1e-12, criterion="sup",
                               in_place=False)
    return _policy_out(solution, terminal)


def ref_policy_evaluation(T, R, policy, gamma, terminal):
    return policy_evaluation(_model(T, R, gamma, terminal), policy, gamma, method="exact").V


def ref_policy_iteration(T, R, gamma, terminal):
    return _policy_out(policy_iteration(_model(T, R, gamma, terminal), gamma, evaluation="exact"),
                       terminal)


def values_and_policy(output, expected):
    """Compare ``(V, policy)``: V within TOL, the policy equal on non-terminal states."""
    if not isinstance(output, (tuple, list)) or len(output) != 2:
        return "the output should be a tuple (V, policy)"
    V, policy = (np.asarray(x) for x in output)
    V_exp, policy_exp = expected
    for name, got, want in (("V", V, V_exp), ("policy", policy, policy_exp)):
        if got.shape != want.shape:
            return f"{name} has shape {got.shape}; expected shape {want.shape}"
    if not np.issubdtype(V.dtype, np.number) or not np.all(np.isfinite(V)):
        return "V should be finite numbers"
    if not np.allclose(V, V_exp, rtol=0, atol=TOL):
        return "V has the right shape but wrong values"
    live = policy_exp >= 0
    whole = np.issubdtype(policy.dtype, np.number) and np.all(np.isfinite(policy)) \
        and np.all(policy == np.round(policy))          # 2.0 is action 2 too
    if not whole:
        return f"policy should hold whole-number actions (got dtype {policy.dtype})"
    if np.any(policy[live] != policy_exp[live]):
        return (f"V is right but the policy is not greedy in it in "
                f"{int(np.sum(policy[live] != policy_exp[live]))} non-terminal states")
    return None


def values(output, expected):
    V = np.asarray(output)
    if V.shape != np.shape(expected):
        return f"the output has shape {V.shape}; expected shape {np.shape(expected)}"
    if not np.issubdtype(V.dtype, np.number) or not np.all(np.isfinite(V)):
        return "the output should be finite numbers"
    if not np.allclose(V, expected, rtol=0, atol=TOL):
        return "the output has the right shape but wrong values"
    return None


# -- known mistakes: one backup each, and the solvers built on it ---------------------------
def _q(T, R, V, gamma, terminal, *, mask=True):
    """Q(s, a) = sum_s' T(s, a, s') [R(s, a, s') + gamma V(s')], optionally ignoring terminals."""
    V_next = np.where(terminal, 0.0, V) if mask else V
    Q = np.einsum("sat,sat->sa", T, R + gamma * V_next)                  # (S, A)
    return np.where(terminal[:, None], 0.0, Q) if mask else Q


def _mistaken(kind):
    """Backup Q -> V and Q-function of one mistake."""
    def q(T, R, V, gamma, terminal):
        if kind == "bootstrap_terminal":
            return _q(T, R, V, gamma, terminal, mask=False)
        g = {"no_discount": 1.0, "reward_only": 0.0}.get(kind, gamma)
        return _q(T, R, V, g, terminal)

    def backup(T, R, V, gamma, terminal):
        Q = q(T, R, V, gamma, terminal)
        return Q.sum(axis=1) if kind == "sum_over_actions" else Q.max(axis=1)
    return q, backup


def _mistaken_solvers(kind):
    q, backup = _mistaken(kind)

    def value_iteration_(T, R, gamma, terminal, tol=1e-10, max_iterations=2000):
        V = np.zeros(T.shape[0])
        with np.errstate(all="ignore"):
            for _ in range(max_iterations):
                V_new = backup(T, R, V, gamma, terminal)
                if not np.all(np.isfinite(V_new)) or np.max(np.abs(V_new - V)) < 1e-12:
                    break
                V = V_new
        return V_new, np.where(terminal, -1, q(T, R, V_new, gamma, terminal).argmax(1))

    def policy_iteration_(T, R, gamma, terminal):
        """The solution's policy iteration reusing the mistaken part: the evaluation when the
        mistake is bootstrapping from terminal states, else the Q of the improvement step."""
        evaluate = policy_evaluation_ if kind == "bootstrap_terminal" else ref_policy_evaluation
        improve_q = _q if kind == "bootstrap_terminal" else q
        policy = np.zeros(T.shape[0], dtype=int)
        with np.errstate(all="ignore"):
            for _ in range(1000):
                V = evaluate(T, R, policy, gamma, terminal)
                Q = improve_q(T, R, V, gamma, terminal)                  # (S, A)
                keep = Q[np.arange(len(policy)), policy] >= Q.max(axis=1) - 1e-12
                improved = np.where(keep, policy, Q.argmax(axis=1))
                if np.array_equal(improved, policy):
                    break
                policy = improved
        return V, np.where(terminal, -1, policy)

    def policy_evaluation_(T, R, policy, gamma, terminal):
        S = T.shape[0]
        V = np.zeros(S)
        one_action = np.zeros((S, T.shape[1]), dtype=bool)
        one_action[np.arange(S), policy] = True
        with np.errstate(all="ignore"):
            for _ in range(5000):
                V_new = q(T, R, V, gamma, terminal)[one_action]          # (S,): Q(s, pi(s))
                if not np.all(np.isfinite(V_new)) or np.max(np.abs(V_new - V)) < 1e-12:
                    break
                V = V_new
        return V_new
    return value_iteration_, policy_evaluation_, policy_iteration_


MESSAGES = {
    "sum_over_actions": "your backup adds up the actions' values; the Bellman optimality "
                        "backup takes the max over actions a",
    "bootstrap_terminal": "your values bootstrap from terminal states: a terminal state has "
                          "value 0 (the episode is over), whatever its rows of T and R say",
    "no_discount": "your backup ignores the discount: the target is R(s,a,s') + gamma V(s')",
    "reward_only": "your backup uses only the reward of the next state, not its value: the "
                   "target is R(s,a,s') + gamma V(s')",
}
KINDS = tuple(MESSAGES)


def _mistakes(which, kinds=KINDS):
    """Mistake objects for the backup (which=0), value iteration (1), policy evaluation (2)
    and policy iteration (3)."""
    found = []
    for kind in kinds:
        if which == 0:
            impl = _mistaken(kind)[1]
        elif kind == "sum_over_actions" and which in (2, 3):
            continue                                 # no backup over all actions there
        else:
            impl = _mistaken_solvers(kind)[which - 1]
        found.append(Mistake(kind, MESSAGES[kind], impl))
    return tuple(found)


EXERCISE = Exercise(
    id="04",
    title="MDPs: Bellman backup, value iteration, policy evaluation, policy iteration",
    references=("tinyrl.mdp",),
    # GridWorld.mdp() builds the model; the solvers of tinyrl.mdp stay out of the sandbox
    allowed=("tinyrl.envs", "tinyrl.mdp.model", "tinyrl.mdp.sparse"),
    checks=(
        Check("bellman_backup", "bellman_backup", 2, backup_inputs, ref_backup,
              description="one sweep of V(s) = max_a sum_s' T [R + gamma V(s')] on random MDPs",
              compare=values, mistakes=_mistakes(0)),
        Check("value_iteration", "value_iteration", 2, value_iteration_inputs, ref_value_iteration,
              description="V* and a greedy policy of random MDPs (gamma < 1)",
              compare=values_and_policy, mistakes=_mistakes(1)),
        Check("value_iteration_room", "value_iteration", 2, room_inputs, ref_value_iteration,
              description="V* and the optimal policy of the 4x3 room (gamma = 1)",
              compare=values_and_policy,
              # the room's terminal states absorb with reward 0 and gamma is 1: only these show
              mistakes=_mistakes(1, ("sum_over_actions", "reward_only"))),
        Check("policy_evaluation", "policy_evaluation", 2, evaluation_inputs,
              ref_policy_evaluation, description="V of a fixed policy on random MDPs",
              compare=values, mistakes=_mistakes(2)),
        Check("policy_iteration", "policy_iteration", 2, policy_iteration_inputs,
              ref_policy_iteration, cases=4,
              description="V* and a greedy policy of random MDPs by policy iteration",
              compare=values_and_policy, mistakes=_mistakes(3)),
    ),
)
