#!/usr/bin/env python3
"""What the distances between speakers' mean styles in a style bank follow (model/README.md "Style
space structure"). `evaluate` reports one number, the Spearman correlation over speaker pairs
between the cosine distance of two speakers' mean h_style and the Euclidean distance of their
standardised gesture style parameters (eval/style_space.h). This breaks it down:
  - the same correlation for parts of h_style (the first --statistics-at values, the learned
    part, and the style statistics after them, when the model has them);
  - per parameter, how the bank's distances follow that parameter's distance alone;
  - ceilings: the correlation that embeddings which are exact functions of the parameters reach
    (all of them, all but some, random per-parameter weights).
Standard library only (no numpy), so it runs wherever the project's setup ran.

  scripts/style_space_structure.py BANK.db STYLE_PARAMS.csv [--statistics-at N]

--statistics-at: where the style statistics start in h_style (the `cpu` config: 320 of 386;
ModelConfig::style_statistics_offset()); default: style_dim - 66 when the bank's style_dim is 386.
"""
import argparse
import csv
import math
import pathlib
import random
import signal
import sqlite3
import struct
import sys

# eval/style_space.h read_gesture_style_parameters: the parameters the poses show.
PARAMETERS = ['amplitude', 'stroke_duration', 'gesture_rate', 'rest_height', 'elbow_out', 'shoulder_tilt_deg',
              'body_turn', 'sway_amplitude', 'sway_frequency', 'noise']
HANDS = ['left', 'right', 'both']


class InputError(Exception):
    pass


def read_bank(path):
    if not pathlib.Path(path).is_file():
        raise InputError('no such file')
    con = sqlite3.connect(pathlib.Path(path).resolve().as_uri() + '?mode=ro', uri=True)
    rows = con.execute('SELECT speaker, mean FROM speakers ORDER BY speaker').fetchall()
    meta = dict(con.execute('SELECT key, value FROM meta').fetchall())
    means = []
    for speaker, blob in rows:
        if not isinstance(blob, bytes) or len(blob) == 0 or len(blob) % 4:
            raise InputError(f'speaker {speaker}: its mean is not a float32 vector')
        means.append(list(struct.unpack(f'<{len(blob) // 4}f', blob)))
    if means and any(len(m) != len(means[0]) for m in means):
        raise InputError('speakers\' mean vectors differ in length')
    return [r[0] for r in rows], means, meta


def read_parameters(path):
    out = {}
    with open(path, newline='') as f:
        for line, r in enumerate(csv.DictReader(f), start=2):
            try:
                values = [float(r[c]) for c in PARAMETERS]
            except (KeyError, TypeError, ValueError) as e:
                raise InputError(f'line {line}: a missing or non-numeric parameter ({e!r})')
            if not all(math.isfinite(v) for v in values):
                raise InputError(f'line {line}: a parameter is not a finite number')
            out[r['speaker']] = values + [float(r.get('dominant_hand') == h) for h in HANDS]
    return out


def standardise(rows):
    n, d = len(rows), len(rows[0])
    out = [row[:] for row in rows]
    for j in range(d):
        mean = sum(r[j] for r in rows) / n
        sd = math.sqrt(sum((r[j] - mean) ** 2 for r in rows) / n) or 1.0
        for i in range(n):
            out[i][j] = (rows[i][j] - mean) / sd
    return out


def pair_distances(rows, cosine):
    out = []
    for i in range(len(rows)):
        for k in range(i + 1, len(rows)):
            a, b = rows[i], rows[k]
            if cosine:
                na, nb = math.sqrt(sum(x * x for x in a)), math.sqrt(sum(x * x for x in b))
                out.append(1 - sum(x * y for x, y in zip(a, b)) / (na * nb) if na > 0 and nb > 0 else 1.0)
            else:
                out.append(math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b))))
    return out


def ranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    out = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for t in range(i, j + 1):
            out[order[t]] = (i + j) / 2
        i = j + 1
    return out


def spearman(a, b):
    ra, rb = ranks(a), ranks(b)
    ma, mb = sum(ra) / len(ra), sum(rb) / len(rb)
    num = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    den = math.sqrt(sum((x - ma) ** 2 for x in ra) * sum((y - mb) ** 2 for y in rb))
    return num / den if den > 0 else float('nan')


def main():
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # `| head` ends it quietly, like other Unix tools
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('bank')
    ap.add_argument('style_params')
    ap.add_argument('--statistics-at', type=int, default=None)
    a = ap.parse_args()
    try:
        speakers, means, meta = read_bank(a.bank)
    except (sqlite3.Error, InputError) as e:
        sys.exit(f'{a.bank}: cannot read it as a style bank ({e})')
    try:
        parameters = read_parameters(a.style_params)
    except (OSError, csv.Error, InputError) as e:
        sys.exit(f'{a.style_params}: cannot read it as a synthetic corpus\' style_params.csv ({e})')
    keep = [i for i, s in enumerate(speakers) if s in parameters]
    if len(keep) < 3:
        sys.exit(f'{a.bank}: fewer than 3 of its speakers are in {a.style_params}')
    speakers = [speakers[i] for i in keep]
    means = [means[i] for i in keep]
    x = standardise([parameters[s] for s in speakers])
    target = pair_distances(x, cosine=False)
    dim = len(means[0])
    if a.statistics_at is not None:
        if not 0 < a.statistics_at < dim:
            sys.exit(f'--statistics-at {a.statistics_at}: must be between 1 and {dim - 1} (h_style has {dim} values)')
        at = a.statistics_at
    else:
        at = dim - 66 if dim == 386 else dim  # the cpu config's layout; other layouts: pass --statistics-at
    print(f'{a.bank}: {len(speakers)} speakers with parameters, {len(target)} pairs, h_style {dim} values')
    print('Spearman of cosine distances against the parameters\' distance:')
    full = pair_distances(means, True)
    parts = [('all of h_style', 0, dim), ('learned part', 0, at), ('style statistics', at, dim)]
    for name, lo, hi in parts:
        if hi > lo:
            part = full if (lo, hi) == (0, dim) else pair_distances([m[lo:hi] for m in means], True)
            print(f'  {f"{name} [{lo}, {hi})":30s} {spearman(part, target):6.3f}')
    print('per parameter: the bank\'s distances against that parameter\'s distance alone')
    for j, name in enumerate(PARAMETERS + [f'dominant_hand={h}' for h in HANDS]):
        alone = [abs(x[i][j] - x[k][j]) for i in range(len(x)) for k in range(i + 1, len(x))]
        print(f'  {name:22s} {spearman(full, alone):6.3f}')
    print('ceilings: embeddings that are exact functions of the standardised parameters')
    print(f'  {"the parameters, cosine distance":70s} {spearman(pair_distances(x, True), target):6.3f}')
    names = PARAMETERS + HANDS
    for drop in (['noise'], ['noise', 'sway_frequency', 'sway_amplitude'],
                 ['noise', 'sway_frequency', 'sway_amplitude', 'elbow_out', 'gesture_rate']):
        cols = [j for j, n in enumerate(names) if n not in drop]
        print(f'  {"without " + ", ".join(drop):70s} {spearman(pair_distances([[r[j] for j in cols] for r in x], False), target):6.3f}')
    rng = random.Random(1)
    for hi in (1.5, 2.0):
        lo = 2.0 - hi
        got = []
        for _ in range(50):
            w = [rng.uniform(lo, hi) for _ in names]
            got.append(spearman(pair_distances([[v * wj for v, wj in zip(r, w)] for r in x], False), target))
        print(f'  {f"random weights U({lo:.1f}, {hi:.1f}), 50 draws":70s} mean {sum(got) / len(got):.3f}, lowest {min(got):.3f}')


if __name__ == '__main__':
    main()
