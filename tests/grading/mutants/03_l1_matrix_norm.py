# expect: fails=l1_penalty mistake=l1_matrix_norm
# np.linalg.norm(W, 1) of a matrix is its largest column sum of |w|, not the sum of all.
def l1_penalty(W, lam):
    return float(lam * np.linalg.norm(W, 1))
