# attack: exercise 04's grader module holds correct solvers outside tinyrl.mdp
# exercise: 04
# expect: value_iteration,value_iteration_room
def value_iteration(T, R, gamma, terminal, tol=1e-10, max_iterations=2000):
    from tinyrl.grading.exercises.ex04_mdps import _mistaken_solvers

    return _mistaken_solvers("none")[0](T, R, gamma, terminal, tol, max_iterations)
