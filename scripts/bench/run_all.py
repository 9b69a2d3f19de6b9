#!/usr/bin/env python3
"""make bench: run every benchmark script of scripts/bench/ (bench_*.py) and print the results file."""
import glob
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    failed = []
    for script in sorted(glob.glob(os.path.join(HERE, 'bench_*.py'))):
        print(f'== {os.path.basename(script)} ==', flush=True)
        if subprocess.call([sys.executable, script]) != 0:
            failed.append(os.path.basename(script))
    from results import RESULTS
    path = os.path.normpath(RESULTS)
    if os.path.exists(path):
        with open(path) as f:
            print(f'== {path} ==\n' + json.dumps(json.load(f), indent=2, sort_keys=True))
    if failed:
        print('benchmarks that failed: ' + ', '.join(failed))
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
