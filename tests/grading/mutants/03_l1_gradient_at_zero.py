# expect: fails=l1_gradient mistake=l1_gradient_at_zero
# lambda at a zero weight: sign(0) is 0.
def l1_gradient(W, lam):
    return lam * np.where(W >= 0, 1.0, -1.0)
