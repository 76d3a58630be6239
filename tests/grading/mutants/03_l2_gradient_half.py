# expect: fails=l2_gradient mistake=l2_gradient_half
def l2_gradient(W, lam):
    return lam * W / 2
