# expect: fails=deeptraffic_score mistake=median_of_steps
# The median over every step of every run, not of the runs' averages.
import numpy as np


def deeptraffic_score(speeds):
    return float(np.median(speeds)), np.mean(speeds, axis=1)
