#!/usr/bin/python3
"""A training run's learning curve against wall-clock time (matplotlib from Debian's
python3-matplotlib).

learning_curve.py LOG.csv -o CURVE.png [--reference RATE --reference-label TEXT] [--title T]
LOG.csv is `swarm train`'s log: per episode its matches, wins (of the population, for the
evolution strategy: every member at +-sigma around the current path) and `seconds`. Plots the
episode's win rate (with its 95% Wilson interval) against the cumulative training minutes,
and, where the log has it (`centre_win_rate`: the strategy's unperturbed path, greedy, on the
same seeds), the current policy's; prints the same as a table. --reference draws a horizontal line (for example P^t's
held-out win rate).
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from report import read_csv, wilson  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--reference", type=float)
    ap.add_argument("--reference-label", default="reference")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    rows = read_csv(a.log)
    if not rows:
        sys.exit(f"learning_curve.py: {a.log}: no episodes")
    minutes, rate, lo, hi, centre = [], [], [], [], []
    elapsed = 0.0
    print("episode  minutes  win rate  (95% CI)  centre")
    for r in rows:
        try:
            elapsed += float(r["seconds"])
            k, n = int(r["wins"]), int(r["matches"])
        except (KeyError, ValueError) as e:
            sys.exit(f"learning_curve.py: {a.log}: episode {r.get('episode', '?')}: bad or missing column ({e})")
        low, high = wilson(k, n)
        minutes.append(elapsed / 60)
        rate.append(k / n if n else 0.0)
        lo.append(low)
        hi.append(high)
        c = r.get("centre_win_rate") or ""
        centre.append(float(c) if c else None)
        shown = f"{100 * centre[-1]:5.1f}%" if c else "     -"
        print(f"{int(r['episode']) + 1:7d}  {elapsed / 60:7.2f}  {100 * rate[-1]:7.1f}%  ({100 * low:.0f}-{100 * high:.0f}%)  {shown}")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(minutes, rate, color="tab:green", marker=".", label="population (every member, episode's matches)")
    ax.fill_between(minutes, lo, hi, color="tab:green", alpha=0.2)
    points = [(m, c) for m, c in zip(minutes, centre) if c is not None]
    if points:
        ax.plot([m for m, _ in points], [c for _, c in points], color="tab:blue", marker=".",
                label="current path, greedy (same seeds)")
    if a.reference is not None:
        ax.axhline(a.reference, color="tab:grey", linestyle="--", label=a.reference_label)
    ax.set_xlabel("training time (minutes, this machine)")
    ax.set_ylabel("win rate against the FSM")
    ax.set_ylim(0, 1)
    ax.set_title(a.title)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)


if __name__ == "__main__":
    main()
