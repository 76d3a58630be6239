# expect: fails=l2_penalty mistake=l2_square_of_sum
def l2_penalty(W, lam):
    return float(0.5 * lam * np.sum(W) ** 2)
