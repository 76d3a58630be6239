# expect: fails=l1_penalty mistake=l1_mean
def l1_penalty(W, lam):
    return float(lam * np.abs(W).mean())
