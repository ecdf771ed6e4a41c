#!/usr/bin/env python3
"""Independent checks of a converted .obj: element counts against the metrics JSON, area against the input.

usage: check_output.py OUTPUT.obj METRICS.json (--input-obj INPUT.obj | --area A) [--tolerance T] [--no-triangles]
Reads the files with nothing but the standard library; exits 1 with the reason on any mismatch.
"""
import argparse
import json
import sys


def read_obj(path):
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts or parts[0].startswith('#'):
                continue
            if parts[0] == 'v':
                vertices.append((float(parts[1]), float(parts[2])))
            elif parts[0] == 'f':
                faces.append([int(p.split('/')[0]) - 1 for p in parts[1:]])
    return vertices, faces


def area(vertices, faces):
    total = 0.0
    for face in faces:
        twice = 0.0
        for k in range(len(face)):
            (x0, y0), (x1, y1) = vertices[face[k]], vertices[face[(k + 1) % len(face)]]
            twice += x0 * y1 - x1 * y0
        total += abs(twice) / 2
    return total


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('output')
    parser.add_argument('metrics')
    parser.add_argument('--input-obj')
    parser.add_argument('--area', type=float)
    parser.add_argument('--tolerance', type=float, default=1e-9)
    parser.add_argument('--no-triangles', action='store_true')
    args = parser.parse_args()

    vertices, faces = read_obj(args.output)
    metrics = json.load(open(args.metrics))
    quads = sum(1 for f in faces if len(f) == 4)
    triangles = sum(1 for f in faces if len(f) == 3)
    problems = []
    if len(faces) != quads + triangles:
        problems.append(f'{len(faces) - quads - triangles} faces are neither quads nor triangles')
    if metrics['quads'] != quads:
        problems.append(f'metrics say {metrics["quads"]} quads, the file has {quads}')
    if metrics['triangles'] != triangles:
        problems.append(f'metrics say {metrics["triangles"]} triangles, the file has {triangles}')
    if metrics['vertices'] != len(vertices):
        problems.append(f'metrics say {metrics["vertices"]} vertices, the file has {len(vertices)}')
    for key in ('quads', 'triangles', 'e_g', 'e_d', 'e_t', 'max_e_g', 'min_scaled_jacobian'):
        if key not in metrics:
            problems.append(f'metrics JSON lacks {key}')
    if 'total' not in metrics.get('timings_ms', {}):
        problems.append('metrics JSON lacks timings_ms.total')
    if args.no_triangles and triangles:
        problems.append(f'{triangles} triangles left in an all-quad mesh')
    if quads == 0:
        problems.append('no quads')
    expected = args.area
    if args.input_obj:
        in_vertices, in_faces = read_obj(args.input_obj)
        expected = area(in_vertices, in_faces)
    if expected is not None:
        got = area(vertices, faces)
        if abs(got - expected) > args.tolerance * max(1.0, abs(expected)):
            problems.append(f'area {got!r} differs from the expected {expected!r}')
    if problems:
        print('\n'.join(problems), file=sys.stderr)
        return 1
    print(f'ok: {quads} quads, {triangles} triangles, {len(vertices)} vertices, area {area(vertices, faces):.12g}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
