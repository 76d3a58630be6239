# expect: fails=dqn_target_fixed,dqn_updates mistake=updates_target
# Right step, then the target network is overwritten with the online weights every step.
_dqn_gradient_step = dqn_gradient_step


def dqn_gradient_step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    loss = _dqn_gradient_step(
        online, target, obs, actions, rewards, next_obs, terminated, gamma, lr
    )
    target.load_parameters_from(online)
    return loss
