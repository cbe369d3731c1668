#!/usr/bin/env python3
"""Metrics of the pfsph_run outputs of scenes/water_crown_3d*.json and scenes/sauce_ball_3d*.json
(docs/PAIRWISE_FORCE.md, section 9). Reads the run directory's particles_*.vtu (zlib-compressed
binary VTK XML as the runner writes them), diagnostics.csv and summary.json; standard library only.

  scene_metrics.py crown DIR [--pool 0.008] [--centre 0.02,0.02] [--dx 0.001]
  scene_metrics.py sauce DIR [--ball 0.018] [--dx 0.001]
  scene_metrics.py cube DIR [--dx 0.0004] [--before 0.04]
  scene_metrics.py jet DIR [--dx 0.0001] [--nozzle-radius 0.0004] [--min 50]
  scene_metrics.py sessile DIR [--above 0.0006]

crown, per frame: splash height (max z of the fluid) above the pool surface, rim radius (mean
distance from the impact axis of the fluid more than 2 dx above the pool), detached pieces
(connected components at links < 1.5 dx that do not touch the pool) with >= 5 particles and
single particles (pieces of 1). sauce, at the end: fluid still in the domain (the rest fell off),
fluid within 3 dx of the ball surface, and the largest polar angle from the top (degrees) that
this wetting film reaches. cube (scenes/cube_to_sphere_*.json): sphericity (sqrt of smallest / largest
eigenvalue of the position covariance) of the frame at --before (falling, before the impact), and at
the end the fraction of sparse particles (fewer than 29 = 88 / 3 neighbours within 2.77 dx: the 3D
lattice count within the refined H, the same radius for every variant), connected components at
links < 1.5 dx with the largest, and the horizontal spread over the relaxed diameter.
jet (scenes/bubble_jet_3d.json), per frame: the pieces (connected components at links < 1.5 dx) of
at least --min particles, the one joined to the nozzle (lowest z) and the detached ones, each
detached one with its particles, equivalent radius (3 N dx^3 / 4 pi)^(1/3) over the nozzle radius,
sphericity (sqrt of smallest / largest eigenvalue of its position covariance) and height; then
the count and mean radius of the detached pieces at the end, against Rayleigh-Plateau's drop of
1.89 nozzle radii (wavelength 9.02 radii).
sessile (2D, scenes/sessile_drop_2d*.json; the wall surface at y = 0), per frame: the contact angle of
a circle fitted (Kasa least squares) to the outermost particle of each of 90 sectors around the
centroid, those above y = --above (the wall's force range H, so the foot the wall pulls out is left
out; examples/2d/contact_angle.cpp's theta_fit_H), then the mean over the last third of the frames.
"""
import base64, csv, glob, json, math, os, struct, sys, zlib


def decode(text, kind):
    text = text.strip()
    first = base64.b64decode(text[:12])
    blocks = struct.unpack('<Q', first[:8])[0]
    hlen = (3 + blocks) * 8
    hchars = -(-hlen // 3) * 4
    header = struct.unpack('<%dQ' % (3 + blocks), base64.b64decode(text[:hchars])[:hlen])
    data = base64.b64decode(text[hchars:])
    out, pos = b'', 0
    for size in header[3:]:
        out += zlib.decompress(data[pos:pos + size])
        pos += size
    fmt = {'Float32': 'f', 'Float64': 'd', 'Int32': 'i', 'Int64': 'q', 'UInt8': 'B'}[kind]
    n = len(out) // struct.calcsize(fmt)
    return struct.unpack('<%d%s' % (n, fmt), out)


def read_points(path):
    text = open(path).read()
    i = text.find('<Points>')
    j = text.find('>', text.find('<DataArray', i)) + 1
    k = text.find('</DataArray>', j)
    kind = 'Float32' if 'Float32' in text[i:j] else 'Float64'
    v = decode(text[j:k], kind)
    return [v[a:a + 3] for a in range(0, len(v), 3)]


def components(x, link):
    cell = link
    grid = {}
    for idx, p in enumerate(x):
        grid.setdefault(tuple(int(math.floor(c / cell)) for c in p), []).append(idx)
    parent = list(range(len(x)))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a
    for key, members in grid.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in grid.get((key[0] + dx, key[1] + dy, key[2] + dz), ()):
                        for i in members:
                            if i < j:
                                d2 = sum((x[i][c] - x[j][c]) ** 2 for c in range(3))
                                if d2 < link * link:
                                    parent[find(i)] = find(j)
    groups = {}
    for i in range(len(x)):
        groups.setdefault(find(i), []).append(i)
    return list(groups.values())


def eigenvalues3(m):
    a = [row[:] for row in m]
    for _ in range(60):
        p, q = max(((i, j) for i in range(3) for j in range(i + 1, 3)), key=lambda ij: abs(a[ij[0]][ij[1]]))
        if abs(a[p][q]) < 1e-30:
            break
        theta = 0.5 * math.atan2(2 * a[p][q], a[q][q] - a[p][p])
        c, s = math.cos(theta), math.sin(theta)
        for k in range(3):
            akp, akq = a[k][p], a[k][q]
            a[k][p], a[k][q] = c * akp - s * akq, s * akp + c * akq
        for k in range(3):
            apk, aqk = a[p][k], a[q][k]
            a[p][k], a[q][k] = c * apk - s * aqk, s * apk + c * aqk
    return sorted(a[i][i] for i in range(3))


def cube(run, dx, before, times, frames):
    f = min(range(len(frames)), key=lambda i: abs(times[i] - before) if i < len(times) else 1e9)
    x = read_points(frames[f])
    n = len(x)
    c = [sum(p[d] for p in x) / n for d in range(3)]
    cov = [[sum((p[a] - c[a]) * (p[b] - c[b]) for p in x) / n for b in range(3)] for a in range(3)]
    ev = eigenvalues3(cov)
    radius = math.sqrt(5.0 / 3.0 * sum(ev))
    x = read_points(frames[-1])
    H = 2.7735 * dx
    grid = {}
    for i, p in enumerate(x):
        grid.setdefault(tuple(int(math.floor(v / H)) for v in p), []).append(i)
    sparse = 0
    for i, p in enumerate(x):
        key = tuple(int(math.floor(v / H)) for v in p)
        count = 0
        for a in (-1, 0, 1):
            for b in (-1, 0, 1):
                for e in (-1, 0, 1):
                    for j in grid.get((key[0] + a, key[1] + b, key[2] + e), ()):
                        if j != i and sum((x[j][d] - p[d]) ** 2 for d in range(3)) < H * H:
                            count += 1
        sparse += 1 if count < 29 else 0
    pieces = components(x, 1.5 * dx)
    spread = max(p[0] for p in x) - min(p[0] for p in x)
    print('# before impact (t = %.4f s): sphericity %.4f, radius %.3f mm; end (t = %.4f s): sparse fraction %.4f, '
          'components %d, largest %d of %d, spread / 2R %.3f' % (
              times[f], math.sqrt(max(ev[0], 0) / ev[2]), 1e3 * radius, times[len(frames) - 1],
              sparse / len(x), len(pieces), max(len(g) for g in pieces), len(x), spread / (2 * radius)))


def shape(x, group):
    n = len(group)
    c = [sum(x[i][d] for i in group) / n for d in range(3)]
    cov = [[sum((x[i][a] - c[a]) * (x[i][b] - c[b]) for i in group) / n for b in range(3)] for a in range(3)]
    ev = eigenvalues3(cov)
    return c, math.sqrt(max(ev[0], 0) / ev[2]) if ev[2] > 0 else 0.0


def jet(dx, nozzle, least, times, frames):
    print('#  t[ms]  particles  nozzle_piece  singles  detached: [N, r_eq/r_nozzle, sphericity, z/r_nozzle] ...')
    for f, path in enumerate(frames):
        x = read_points(path)
        t = times[f] if f < len(times) else float('nan')
        pieces = sorted(components(x, 1.5 * dx), key=lambda g: min(x[i][2] for i in g))
        big = [g for g in pieces if len(g) >= least]
        small = sum(len(g) for g in pieces if len(g) < least)
        attached = big[0] if big and min(x[i][2] for i in big[0]) < 2 * dx else None
        detached = [g for g in big if g is not attached]
        desc = []
        for g in detached:
            c, sph = shape(x, g)
            r = (3.0 * len(g) / (4.0 * math.pi)) ** (1.0 / 3.0) * dx
            desc.append((len(g), r / nozzle, sph, c[2] / nozzle))
        print('%8.2f %10d %13d %8d  %s' % (1e3 * t, len(x), len(attached) if attached else 0, small,
                                            ' '.join('[%d %.2f %.3f %.1f]' % d for d in desc)))
    if desc:
        print('# end: %d detached pieces of >= %d particles, r_eq / r_nozzle mean %.2f (min %.2f, max %.2f; '
              'Rayleigh-Plateau 1.89), sphericity mean %.3f (min %.3f)' % (
                  len(desc), least, sum(d[1] for d in desc) / len(desc), min(d[1] for d in desc),
                  max(d[1] for d in desc), sum(d[2] for d in desc) / len(desc), min(d[2] for d in desc)))


def solve3(m):
    """Gauss-Jordan on the 3 x 4 augmented matrix m; None if singular."""
    for i in range(3):
        if abs(m[i][i]) < 1e-300:
            return None
        piv = m[i][i]
        m[i] = [v / piv for v in m[i]]
        for r in range(3):
            if r != i:
                f = m[r][i]
                m[r] = [a - f * b for a, b in zip(m[r], m[i])]
    return [m[i][3] for i in range(3)]


def contact_angle(x, above, sectors=90):
    """Angle (degrees) where the circle fitted to the outline above y = above meets y = 0."""
    cx = sum(p[0] for p in x) / len(x)
    cy = sum(p[1] for p in x) / len(x)
    outer = {}
    for p in x:
        r = math.hypot(p[0] - cx, p[1] - cy)
        k = min(sectors - 1, int((math.atan2(p[1] - cy, p[0] - cx) + math.pi) / (2 * math.pi) * sectors))
        if r > outer.get(k, (-1, None))[0]:
            outer[k] = (r, p)
    m = [[0.0] * 4 for _ in range(3)]
    used = 0
    for r, p in outer.values():
        if p[1] < above:
            continue
        row = (p[0], p[1], 1.0, -(p[0] * p[0] + p[1] * p[1]))
        for i in range(3):
            for j in range(4):
                m[i][j] += row[i] * row[j]
        used += 1
    sol = solve3(m) if used >= 5 else None
    if sol is None:
        return float('nan')
    a, b, c = sol
    rc2 = 0.25 * (a * a + b * b) - c
    if rc2 <= 0:
        return float('nan')
    return math.degrees(math.acos(max(-1.0, min(1.0, 0.5 * b / math.sqrt(rc2)))))


def sessile(above, times, frames):
    print('#  t[s]  theta[deg]  particles')
    angles = []
    for f, path in enumerate(frames):
        x = read_points(path)
        theta = contact_angle(x, above)
        print('%7.4f %11.2f %10d' % (times[f] if f < len(times) else float('nan'), theta, len(x)))
        if 3 * f >= 2 * (len(frames) - 1):
            angles.append(theta)
    print('# contact angle over the last third of the frames: %.2f deg (%d frames, fit above y = %g)' % (
        sum(angles) / len(angles), len(angles), above))


def option(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


def main():
    what, run = sys.argv[1], sys.argv[2]
    dx = float(option('--dx', '0.001'))
    frames = sorted(glob.glob(os.path.join(run, 'particles_*.vtu')))
    summary = json.load(open(os.path.join(run, 'summary.json')))
    rows = list(csv.DictReader(open(os.path.join(run, 'diagnostics.csv'))))
    times = [float(r['time']) for r in rows]
    print('# %s: %s, %s fluid particles, %s steps, wall %.1f s, %.1f ms/step, status %s' % (
        run, summary.get('scene'), summary.get('particles', {}).get('fluid'), summary.get('steps'),
        summary.get('wall_time_s', 0), summary.get('ms_per_step', 0), summary.get('status')))
    if what == 'sessile':
        sessile(float(option('--above', '0.0006')), times, frames)
    elif what == 'jet':
        jet(float(option('--dx', '0.0001')), float(option('--nozzle-radius', '0.0004')),
            int(option('--min', '50')), times, frames)
    elif what == 'cube':
        cube(run, float(option('--dx', '0.0004')), float(option('--before', '0.04')), times, frames)
    elif what == 'crown':
        pool = float(option('--pool', '0.008'))
        cx, cy = (float(v) for v in option('--centre', '0.02,0.02').split(','))
        print('#  t[ms]  splash_height[mm]  rim_radius[mm]  pieces>=5  singles  fluid')
        best = (0, 0, 0)
        for f, path in enumerate(frames):
            x = read_points(path)
            t = times[f] if f < len(times) else float('nan')
            top = max(p[2] for p in x) - pool
            up = [p for p in x if p[2] > pool + 2 * dx]
            rim = sum(math.hypot(p[0] - cx, p[1] - cy) for p in up) / len(up) if up else 0
            pieces = components(x, 1.5 * dx)
            detached = [g for g in pieces if min(x[i][2] for i in g) > pool + dx]
            big = sum(1 for g in detached if len(g) >= 5)
            singles = sum(1 for g in detached if len(g) == 1)
            if t > 0.0025 and top > best[1]:
                best = (t, top, rim)
            print('%8.2f %17.2f %15.2f %10d %8d %6d' % (1e3 * t, 1e3 * top, 1e3 * rim, big, singles, len(x)))
        print('# highest splash after impact: %.2f mm at t = %.1f ms, rim radius %.2f mm' % (
            1e3 * best[1], 1e3 * best[0], 1e3 * best[2]))
    else:
        ball = float(option('--ball', '0.018'))
        x = read_points(frames[-1])
        first = int(rows[0]['sauce_count'])
        film = [p for p in x if math.sqrt(sum(c * c for c in p)) < ball + 3 * dx]
        polar = [math.degrees(math.acos(max(-1.0, min(1.0, p[2] / math.sqrt(sum(c * c for c in p))))))
                 for p in film]
        print('# end t = %.3f s: fluid in the domain %d of %d (%.3f), within 3 dx of the ball %d (%.3f), '
              'film reaches %.1f deg from the top' % (times[-1], len(x), first, len(x) / first, len(film),
                                                      len(film) / first, max(polar) if polar else 0))


if __name__ == '__main__':
    main()
