# expect: fails=l1_penalty mistake=l1_no_lambda
def l1_penalty(W, lam):
    return float(np.abs(W).sum())
