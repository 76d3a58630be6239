# expect: fails=deeptraffic_score mistake=mean_of_runs
# Averages the runs' averages instead of taking their median.
import numpy as np


def deeptraffic_score(speeds):
    averages = np.mean(speeds, axis=1)
    return float(np.mean(averages)), averages
