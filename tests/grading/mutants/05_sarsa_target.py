# expect: fails=q_learning mistake=sarsa_target
# The loop picks the next action first and bootstraps from Q(s', a') of that action (SARSA's
# target) instead of max_a' Q(s', a').
import numpy as np


def q_learning(env, *, episodes, alpha, gamma, epsilon, seed):
    rng = np.random.default_rng(seed)
    Q = np.zeros((env.observation_space.n, env.action_space.n))
    for episode in range(episodes):
        state, _ = env.reset(seed=seed if episode == 0 else None)
        action = epsilon_greedy(Q[state], epsilon, rng)
        done = False
        while not done:
            next_state, reward, terminated, truncated, _ = env.step(action)
            next_action = epsilon_greedy(Q[next_state], epsilon, rng)
            target = reward if terminated else reward + gamma * Q[next_state, next_action]
            Q[state, action] += alpha * (target - Q[state, action])
            state, action, done = next_state, next_action, terminated or truncated
    return Q
