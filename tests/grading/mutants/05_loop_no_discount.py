# expect: fails=q_learning mistake=loop_no_discount
# The loop passes gamma = 1 to the update whatever gamma it is given.
import numpy as np


def q_learning(env, *, episodes, alpha, gamma, epsilon, seed):
    rng = np.random.default_rng(seed)
    Q = np.zeros((env.observation_space.n, env.action_space.n))
    for episode in range(episodes):
        state, _ = env.reset(seed=seed if episode == 0 else None)
        done = False
        while not done:
            action = epsilon_greedy(Q[state], epsilon, rng)
            next_state, reward, terminated, truncated, _ = env.step(action)
            Q = q_learning_update(Q, state, action, reward, next_state, terminated, alpha, 1.0)
            state, done = next_state, terminated or truncated
    return Q
