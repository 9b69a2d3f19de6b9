"""Shared by the benchmark scripts: print a figure next to its target and store it in
build/bench/results.json (one key per figure) so regressions show between sessions."""
import json
import os

RESULTS = os.path.join(os.path.dirname(__file__), '..', '..', 'build', 'bench', 'results.json')


def record(key, value, unit='', target=''):
    """Print ``key: value unit   (target)`` and merge ``{key: value}`` into results.json."""
    print(f'{key}: {value:.3f} {unit}'.rstrip() + (f'   ({target})' if target else ''), flush=True)
    path = os.path.normpath(RESULTS)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    data = {}
    if os.path.exists(path):
        try:
            with open(path) as f:
                data = json.load(f)
        except (OSError, ValueError):
            data = {}
    data[key] = round(float(value), 4)
    with open(path, 'w') as f:
        json.dump(data, f, indent=2, sort_keys=True)
