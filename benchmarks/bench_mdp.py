"""Benchmark: tinyrl's value iteration against pymdptoolbox's ValueIteration on slip grids.

Run ``python benchmarks/bench_mdp.py`` (``--sizes 10 30`` for a short run). Not a test.

The MDPs: ``GridWorld.open_grid(N)``, an open N x N room (start bottom left, +1 exit top
right), living reward -0.04, moves 0.8 / 0.1 / 0.1, discount gamma = 0.96 (pymdptoolbox
needs gamma < 1). The same stopping rule on both sides: pymdptoolbox's, the first sweep
whose change has span ``max d - min d < epsilon (1 - gamma) / gamma`` with epsilon = 0.01
(``value_iteration(..., criterion="span")``), from V = 0; the iteration counts must match.

Forms, each run in its own process so that peak memory is its own:

- ``tinyrl-sparse``: ``env.mdp(sparse=True)`` (set-up) and ``value_iteration`` (solve);
- ``tinyrl-dense``: ``env.mdp()``, at most 2000 states (GridWorld's dense limit);
- ``mdptoolbox-dense``: the (A, S, S) array built from the same model, then
  ``ValueIteration(P, R, gamma, epsilon)`` (set-up: its constructor bounds the iterations)
  and ``run()`` (solve); skipped above ~6 GB;
- ``mdptoolbox-sparse``: one ``scipy.sparse.csr_matrix`` per action, same calls; skipped
  above 10 000 states, where its constructor's loop over states (``_boundIter``, one sparse
  column per state and action) would take hours.

Reported per form and N: set-up and solve time (wall clock; CPU time in brackets; the best
of up to ``--repeat`` runs when a run takes under a second), sweeps,
and peak memory: the rise of the process's peak resident set over the set-up and solve
(Linux: the peak is reset through /proc/self/clear_refs after the world is built, so the
world itself is not counted), and the process's total peak. Then the ratios of
pymdptoolbox's best form to tinyrl's sparse form, set-up included. Timings on a shared
machine are noisy; the ratios within one run are what count.
"""

import argparse
import json
import os
import resource
import subprocess
import sys
import time

import numpy as np

GAMMA, EPSILON = 0.96, 0.01
THRESHOLD = EPSILON * (1 - GAMMA) / GAMMA  # pymdptoolbox's span threshold
MAX_DENSE_BYTES = 6e9
MAX_SPARSE_TOOLBOX_STATES = 10_000
FORMS = ("tinyrl-sparse", "tinyrl-dense", "mdptoolbox-dense", "mdptoolbox-sparse")


class Clock:
    """Wall and CPU seconds of a block: ``with clock: ...`` then ``clock.wall``, ``clock.cpu``."""

    def __enter__(self):
        self._wall, self._cpu = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc):
        self.wall = time.perf_counter() - self._wall
        self.cpu = time.process_time() - self._cpu


def resident_mb(field):
    """VmRSS (now) or VmHWM (peak since the last reset) of this process, in MB."""
    with open("/proc/self/status") as status:
        line = next(line for line in status if line.startswith(field))
    return int(line.split()[1]) / 1024


def reset_peak():
    """Make the kernel's peak resident set start again from the current one (Linux)."""
    with open("/proc/self/clear_refs", "w") as refs:
        refs.write("5")


def toolbox_inputs(model, dense):
    """pymdptoolbox's P (A arrays or CSR matrices of shape (S, S)) and R (S, A) from a SparseMDP."""
    S, A, K = model.successors.shape
    rows = np.broadcast_to(np.arange(S)[:, None], (S, K))
    if dense:
        P = np.zeros((A, S, S))
        for a in range(A):  # one (S, S) slice per action; duplicates add up
            np.add.at(P[a], (rows, model.successors[:, a]), model.probabilities[:, a])
    else:
        import scipy.sparse

        P = [
            scipy.sparse.csr_matrix(
                (model.probabilities[:, a].ravel(), (rows.ravel(), model.successors[:, a].ravel())),
                shape=(S, S),
            )
            for a in range(A)
        ]
    return P, np.ascontiguousarray(model.expected_rewards)


def set_up_and_solve(form, env):
    """One timed set-up and solve: (setup Clock, solve Clock, V, policy, sweeps)."""
    import mdptoolbox.mdp

    from tinyrl.mdp import value_iteration

    setup, solve = Clock(), Clock()
    if form.startswith("tinyrl"):
        with setup:
            model = env.mdp(sparse=form == "tinyrl-sparse")
        with solve:
            sol = value_iteration(model, GAMMA, tol=THRESHOLD, criterion="span")
        return setup, solve, sol.V, sol.policy, sol.iterations
    with setup:
        P, R = toolbox_inputs(env.mdp(sparse=True), dense=form == "mdptoolbox-dense")
        vi = mdptoolbox.mdp.ValueIteration(P, R, GAMMA, epsilon=EPSILON)
    with solve:
        vi.run()
    return setup, solve, np.array(vi.V), np.array(vi.policy), vi.iter


def run_one(form, n, repeat):
    """Set up and solve one form on the N x N grid; return its measurements as a dict.

    Runs shorter than a second are repeated (up to ``repeat`` times) and the fastest set-up
    and solve are kept; memory is that of the first run.
    """
    import mdptoolbox.mdp  # noqa: F401     imported before the memory baseline
    import scipy.sparse  # noqa: F401     likewise: its import is not in the memory rise

    from tinyrl.envs import GridWorld

    env = GridWorld.open_grid(n)  # the world itself: common to every form
    reset_peak()
    base = resident_mb("VmRSS")
    setup, solve, V, policy, iterations = set_up_and_solve(form, env)
    peak = resident_mb("VmHWM") - base
    runs = [(setup, solve)]
    while len(runs) < repeat and sum(c.wall for c in runs[0]) < 1.0:
        runs.append(set_up_and_solve(form, env)[:2])
    return dict(
        form=form,
        n=n,
        states=env.n_states,
        runs=len(runs),
        setup=min(r[0].wall for r in runs),
        setup_cpu=min(r[0].cpu for r in runs),
        solve=min(r[1].wall for r in runs),
        solve_cpu=min(r[1].cpu for r in runs),
        iterations=int(iterations),
        peak_mb=peak,
        rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        V=V.tolist() if V.size <= 1_000_000 else None,
        policy=policy.tolist() if policy.size <= 1_000_000 else None,
    )


def skip_reason(form, n):
    """Why a form is not run at this size, or None."""
    S = n * n
    if form == "tinyrl-dense" and S > 2000:
        return f"{S} states: above GridWorld's dense limit of 2000 (use the sparse form)"
    if form == "mdptoolbox-dense" and 4 * S * S * 8 > MAX_DENSE_BYTES:
        return (
            f"needs {4 * S * S * 8 / 1e9:.0f} GB for P (A, S, S) > {MAX_DENSE_BYTES / 1e9:.0f} GB"
        )
    if form == "mdptoolbox-sparse" and S > MAX_SPARSE_TOOLBOX_STATES:
        return (
            f"{S} states: its constructor loops over states in Python (_boundIter, one sparse "
            f"column per state and action): ~S^2 work, hours at this size"
        )
    return None


def in_subprocess(form, n, repeat):
    """Run one form in a fresh Python process (its own peak memory); None if it failed."""
    out = subprocess.run(
        [sys.executable, __file__, "--one", form, str(n), "--repeat", str(repeat)],
        capture_output=True,
        text=True,
    )
    if out.returncode != 0:
        print(f"  {form} N={n} failed: {out.stderr.strip().splitlines()[-1:]}")
        return None
    return json.loads(out.stdout.strip().splitlines()[-1])


def report(results):
    print(
        f"\n{'form':<18} {'N':>5} {'states':>8} {'set-up ms (CPU)':>21} {'solve ms (CPU)':>21} "
        f"{'sweeps':>6} {'peak +MB':>9} {'RSS MB':>7}"
    )
    for r in results:
        ms = {key: 1000 * r[key] for key in ("setup", "setup_cpu", "solve", "solve_cpu")}
        print(
            f"{r['form']:<18} {r['n']:>5} {r['states']:>8} "
            f"{ms['setup']:>10.2f} ({ms['setup_cpu']:>8.2f}) "
            f"{ms['solve']:>10.2f} ({ms['solve_cpu']:>8.2f}) "
            f"{r['iterations']:>6} {r['peak_mb']:>9.1f} {r['rss_mb']:>7.0f}"
        )
    print(
        "\nratios, pymdptoolbox's best form / tinyrl-sparse (set-up + solve; wall, CPU in brackets)"
    )
    for n in sorted({r["n"] for r in results}):
        ours = next((r for r in results if r["n"] == n and r["form"] == "tinyrl-sparse"), None)
        theirs = [r for r in results if r["n"] == n and r["form"].startswith("mdptoolbox")]
        if ours is None or not theirs:
            print(f"  N={n}: no pymdptoolbox form ran" if ours else f"  N={n}: tinyrl missing")
            continue
        best = min(theirs, key=lambda r: r["setup"] + r["solve"])
        wall = (best["setup"] + best["solve"]) / (ours["setup"] + ours["solve"])
        cpu = (best["setup_cpu"] + best["solve_cpu"]) / (ours["setup_cpu"] + ours["solve_cpu"])
        same = best["iterations"] == ours["iterations"]
        agree = ""
        if best["V"] is not None and ours["V"] is not None:
            dV = np.abs(np.array(best["V"]) - np.array(ours["V"])).max()
            agree = (
                f", max |V diff| {dV:.1e}, policies agree on "
                f"{np.mean(np.array(best['policy']) == np.array(ours['policy'])):.1%} of states"
            )
        print(
            f"  N={n}: {best['form']} / tinyrl-sparse = {wall:.1f}x ({cpu:.1f}x); "
            f"sweeps {best['iterations']} vs {ours['iterations']} "
            f"({'same' if same else 'DIFFERENT'})"
            f"{agree}; peak memory {best['peak_mb']:.0f} MB vs {ours['peak_mb']:.0f} MB"
        )


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 30, 100, 1000])
    parser.add_argument("--forms", nargs="+", default=list(FORMS), choices=FORMS)
    parser.add_argument(
        "--repeat",
        type=int,
        default=7,
        help="best of this many runs for runs under a second (default 7)",
    )
    parser.add_argument("--one", nargs=2, metavar=("FORM", "N"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.one:
        print(json.dumps(run_one(args.one[0], int(args.one[1]), args.repeat)))
        return
    print(
        f"slip grids N x N, gamma = {GAMMA}, pymdptoolbox's rule: span < {THRESHOLD:.3g} "
        f"(epsilon {EPSILON}); {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f}"
    )
    results = []
    for n in args.sizes:
        for form in args.forms:
            reason = skip_reason(form, n)
            if reason:
                print(f"  skip {form} N={n}: {reason}")
                continue
            print(f"  run  {form} N={n} ...", flush=True)
            result = in_subprocess(form, n, args.repeat)
            if result:
                results.append(result)
    report(results)


if __name__ == "__main__":
    main()
