# expect: fails=l2_gradient mistake=l2_gradient_no_lambda
def l2_gradient(W, lam):
    return W.copy()
