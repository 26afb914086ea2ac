#!/usr/bin/env python3
"""faultnav's `fis eval` against the Octave fuzzy-logic-toolkit's evalfis on random Sugeno
systems: every MATLAB term kind, constant and linear outputs, AND/OR rules with weights,
negation, and Octave's hedges (.05, .15, .2, .3, .4) in antecedents and consequents, three
outputs each. Exit 77 (skipped) where Octave or the toolkit is absent.

usage: check_evalfis.py FAULTNAV [SYSTEMS] [ROWS]   (seed from FAULTNAV_TEST_SEED)
"""
import os
import random
import shutil
import subprocess
import sys
import tempfile

TERM_KINDS = ["trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf", "smf", "zmf", "pimf"]
AND_METHODS = ["min", "prod", "algebraic_product", "einstein_product", "hamacher_product", "bounded_difference"]
# The toolkit has no probor (MATLAB's name for algebraic_sum).
OR_METHODS = ["max", "algebraic_sum", "einstein_sum", "bounded_sum"]
HEDGE_FRACTIONS = [0.0, 0.05, 0.15, 0.2, 0.3, 0.4]


def term_parameters(rng, kind, lo, hi):
    """Valid MATLAB parameters of `kind` on [lo, hi]."""
    width = hi - lo
    p = sorted(rng.uniform(lo - 0.2 * width, hi + 0.2 * width) for _ in range(4))
    spread = rng.uniform(0.05, 0.4) * width
    centre = rng.uniform(lo, hi)
    if kind == "trimf":
        return [p[0], p[1], p[3]]
    if kind in ("trapmf", "pimf"):
        return p
    if kind == "gaussmf":
        return [spread, centre]
    if kind == "gauss2mf":
        return [spread, centre - 0.1 * width, spread * 0.7, centre + 0.1 * width]
    if kind == "gbellmf":
        return [spread, rng.randint(1, 4), centre]  # the toolkit takes integral b only
    if kind == "sigmf":
        return [rng.choice([-1, 1]) * 8 / width, centre]
    if kind in ("dsigmf", "psigmf"):
        a = 8 / width
        return [a, p[1], a if kind == "dsigmf" else -a, p[2]]
    return [p[1], p[2]]  # smf, zmf


def index(rng, count, allow_zero=True):
    """A rule index as Octave writes it: term, sign (NOT) and hedge fraction."""
    if allow_zero and rng.random() < 0.25:
        return "0"
    value = rng.randint(1, count) + rng.choice(HEDGE_FRACTIONS)
    return f"{'-' if rng.random() < 0.3 else ''}{value:.2f}"


def random_system(rng, name):
    inputs = []
    for i in range(rng.randint(2, 3)):
        lo = rng.uniform(-5, 0)
        hi = lo + rng.uniform(1, 10)
        kinds = rng.sample(TERM_KINDS, rng.randint(2, 4))
        inputs.append((lo, hi, [(kind, term_parameters(rng, kind, lo, hi)) for kind in kinds]))
    lines = ["[System]", f"Name='{name}'", "Type='sugeno'", "Version=2.0", f"NumInputs={len(inputs)}",
             "NumOutputs=3", "NumRules=12", f"AndMethod='{rng.choice(AND_METHODS)}'",
             f"OrMethod='{rng.choice(OR_METHODS)}'", "ImpMethod='prod'", "AggMethod='sum'", "DefuzzMethod='wtaver'"]
    for i, (lo, hi, terms) in enumerate(inputs, 1):
        lines += ["", f"[Input{i}]", f"Name='in{i}'", f"Range=[{lo!r} {hi!r}]", f"NumMFs={len(terms)}"]
        lines += [f"MF{k}='t{k}':'{kind}',[{' '.join(repr(v) for v in p)}]" for k, (kind, p) in enumerate(terms, 1)]
    for o in range(1, 4):
        lines += ["", f"[Output{o}]", f"Name='out{o}'", "Range=[-50 50]", "NumMFs=3",
                  f"MF1='c':'constant',[{rng.uniform(-20, 20)!r}]", f"MF2='d':'constant',[{rng.uniform(-20, 20)!r}]",
                  f"MF3='l':'linear',[{' '.join(repr(rng.uniform(-3, 3)) for _ in range(len(inputs) + 1))}]"]
    lines += ["", "[Rules]"]
    for _ in range(12):
        antecedents = [index(rng, len(terms)) for _, _, terms in inputs]
        if all(a == "0" for a in antecedents):
            antecedents[0] = "1"
        consequents = [index(rng, 3, allow_zero=False) for _ in range(3)]
        weight = rng.choice([1, 1, 0.5, 0.8])
        lines.append(f"{' '.join(antecedents)}, {' '.join(consequents)} ({weight}) : {rng.choice([1, 2])}")
    return "\n".join(lines) + "\n", inputs


def octave_available():
    if shutil.which("octave") is None:
        return False
    probe = subprocess.run(["octave", "--no-gui", "-q", "--eval", "pkg load fuzzy-logic-toolkit"],
                           capture_output=True, text=True)
    return probe.returncode == 0


def octave_outputs(fis_path, rows_path):
    script = ("pkg load fuzzy-logic-toolkit; "
              f"fis = readfis('{fis_path}'); x = load('{rows_path}'); y = evalfis(x, fis); "
              "printf('%s\\n', strtrim(sprintf([repmat('%.17g ', 1, columns(y)) ';'], y')));")
    out = subprocess.run(["octave", "--no-gui", "-q", "--eval", script], capture_output=True, text=True)
    if not out.stdout.strip():
        raise RuntimeError(f"Octave refused {fis_path}:\n{out.stderr}")
    return [[float(v) for v in row.split()] for row in out.stdout.strip().split(";") if row.strip()]


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    faultnav = sys.argv[1]
    systems = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    rows = int(sys.argv[3]) if len(sys.argv) > 3 else 200
    if not octave_available():
        print("octave or its fuzzy-logic-toolkit is not installed: skipped")
        return 77
    rng = random.Random(int(os.environ.get("FAULTNAV_TEST_SEED", "20261214")))
    worst = 0.0
    compared = 0
    with tempfile.TemporaryDirectory() as tmp:
        for s in range(systems):
            text, inputs = random_system(rng, f"random{s}")
            fis_path = os.path.join(tmp, f"random{s}.fis")
            rows_path = os.path.join(tmp, f"random{s}.txt")
            with open(fis_path, "w") as f:
                f.write(text)
            x = [[rng.uniform(lo, hi) for lo, hi, _ in inputs] for _ in range(rows)]
            with open(rows_path, "w") as f:
                f.write("\n".join(" ".join(repr(v) for v in row) for row in x) + "\n")
            want = octave_outputs(fis_path, rows_path)
            with open(rows_path) as f:
                got_text = subprocess.run([faultnav, "fis", "eval", fis_path], stdin=f, capture_output=True,
                                          text=True, check=True).stdout
            got = [[float(v) for v in line.split()] for line in got_text.splitlines()]
            assert len(got) == len(want) == rows, (len(got), len(want))
            for r in range(rows):
                for o in range(3):
                    if want[r][o] != want[r][o]:  # NaN: no rule fired, Octave has no value there
                        continue
                    error = abs(got[r][o] - want[r][o])
                    if error > 1e-9 * max(1.0, abs(want[r][o])):
                        print(text)
                        print(f"system {s} row {r} ({x[r]}) output {o + 1}: faultnav {got[r][o]!r}, "
                              f"Octave {want[r][o]!r}")
                        return 1
                    worst = max(worst, error)
                    compared += 1
    print(f"{systems} random systems, {compared} outputs equal Octave's evalfis (worst difference {worst:.3g})")
    return 0 if compared > systems * rows else 1


if __name__ == "__main__":
    sys.exit(main())
