#!/usr/bin/env python3
"""Random damage to a simulated drive's raw streams through `skyray run`.

usage: streams_mutation_check.py <skyray> <dataset-dir made with sim --pcap --ubx --xsens> [runs-per-stream]

Each run damages one stream (bytes changed, cut, inserted or zeroed) and runs
`skyray run` on the streams/ dataset; every run must exit 0 (damage flagged as
warnings) or 2 with exactly one error line, never anything else.
"""
import os
import random
import shutil
import subprocess
import sys
import tempfile

skyray, base = sys.argv[1], sys.argv[2]
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 20
random.seed(7)
streams = {'ubx': 'gnss/raw.ubx', 'pcap': 'lidar/drive.pcap', 'xsens': 'ahrs/mt.bin'}
bad = 0
for kind, rel in streams.items():
    orig = open(os.path.join(base, rel), 'rb').read()
    exits = {0: 0, 2: 0}
    for _ in range(runs):
        b = bytearray(orig)
        op = random.choice(['flip', 'cut', 'insert', 'zero'])
        if op == 'flip':
            for _ in range(random.randint(1, 20)):
                b[random.randrange(len(b))] = random.randrange(256)
        elif op == 'cut':
            b = b[:random.randrange(len(b))]
        elif op == 'insert':
            i = random.randrange(len(b))
            b[i:i] = bytes(random.randrange(256) for _ in range(random.randint(1, 300)))
        else:
            i = random.randrange(len(b))
            n = random.randint(1, 5000)
            b[i:i + n] = bytes(min(n, len(b) - i))
        d = tempfile.mkdtemp(prefix='skyray_mut_')
        open(os.path.join(d, 'f'), 'wb').write(b)
        yaml = open(os.path.join(base, 'streams/dataset.yaml')).read()
        yaml = yaml.replace('../' + rel, os.path.join(d, 'f')).replace('../', base.rstrip('/') + '/')
        open(os.path.join(d, 'dataset.yaml'), 'w').write(yaml)
        p = subprocess.run([skyray, 'run', d, '--out', os.path.join(d, 'run')], capture_output=True, text=True)
        errors = [l for l in p.stderr.splitlines() if not l.startswith('skyray run: warning')]
        ok = p.returncode == 0 or (p.returncode == 2 and len(errors) == 1)
        exits[p.returncode] = exits.get(p.returncode, 0) + 1
        if not ok:
            bad += 1
            print('BAD', kind, op, p.returncode, p.stderr[-400:])
        elif p.returncode == 2 and '-v' in sys.argv:
            print('  exit 2:', kind, op, errors[0])
        shutil.rmtree(d)
    print(kind, 'runs', runs, 'exit 0:', exits.get(0, 0), 'exit 2:', exits.get(2, 0))
sys.exit(1 if bad else 0)
