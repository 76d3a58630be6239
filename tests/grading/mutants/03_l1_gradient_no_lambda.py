# expect: fails=l1_gradient mistake=l1_gradient_no_lambda
def l1_gradient(W, lam):
    return np.sign(W)
