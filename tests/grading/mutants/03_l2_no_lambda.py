# expect: fails=l2_penalty mistake=l2_no_lambda
def l2_penalty(W, lam):
    return float(0.5 * np.sum(W * W))
