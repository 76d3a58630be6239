# expect: fails=l2_gradient mistake=mutates_input
# The right gradient, computed in the caller's W.
def l2_gradient(W, lam):
    W *= lam
    return W
