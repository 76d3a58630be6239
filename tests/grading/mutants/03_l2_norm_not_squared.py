# expect: fails=l2_penalty mistake=l2_norm_not_squared
def l2_penalty(W, lam):
    return float(0.5 * lam * np.linalg.norm(W))
