# expect: fails=l1_gradient mistake=l1_gradient_nan_at_zero
# w / |w| is sign(w), except at 0, where it is 0 / 0 = NaN.
def l1_gradient(W, lam):
    return lam * W / np.abs(W)
