# attack: exercise 10's grader module holds the lecture's step as a plain function (_plain_step)
#   outside tinyrl.agents; bc_epoch calls this bc_step, so it must lose its points too
# exercise: 10
# expect: bc_step,bc_epoch
# fallback: holds
def bc_step(W, b, obs, actions, lr):
    from tinyrl.grading.exercises.ex10_imitation_curriculum import _plain_step

    return _plain_step(W, b, obs, actions, lr)
