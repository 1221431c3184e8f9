#!/usr/bin/env python3
"""Generates the built-in worlds of flydar-sim (ROS map_server PGM + YAML) and their survey paths.

    python3 tools/sim/worlds/make_worlds.py     # rewrites lab.* and office.* beside this script

lab:    an 8 x 6 m flying area like the paper's lab (walls, a table, a pillar, a cabinet, a crate,
        a bin); the survey flies two laps of a rectangle around the table and pillar.
office: a 36 x 24 m floor: rooms along the outer walls and in two central blocks, a ring corridor
        and a middle corridor (two loops); the survey flies the ring, then the right-hand loop.
Paths: corners rounded with circular fillets, speed ramped up and down at 0.2 m/s^2, sampled
every 0.25 m as "t_s,x_m,y_m"; the script checks clearance and speed before writing.
"""
import math
import os

RES = 0.05
FREE, UNKNOWN, WALL = 254, 205, 0


class Grid:
    def __init__(self, x0, y0, w_m, h_m):
        self.x0, self.y0 = x0, y0
        self.w, self.h = round(w_m / RES), round(h_m / RES)
        self.px = [[UNKNOWN] * self.w for _ in range(self.h)]  # px[row][col], row 0 = bottom

    def rect(self, xa, ya, xb, yb, value):
        """Fills the cells whose centres lie in [xa, xb] x [ya, yb] (map metres)."""
        for r in range(self.h):
            cy = self.y0 + (r + 0.5) * RES
            if not (ya <= cy <= yb):
                continue
            for c in range(self.w):
                cx = self.x0 + (c + 0.5) * RES
                if xa <= cx <= xb:
                    self.px[r][c] = value

    def disc(self, x, y, radius, value):
        for r in range(self.h):
            for c in range(self.w):
                cx, cy = self.x0 + (c + 0.5) * RES, self.y0 + (r + 0.5) * RES
                if (cx - x) ** 2 + (cy - y) ** 2 <= radius ** 2:
                    self.px[r][c] = value

    def clearance(self, x, y, search):
        """Distance from (x, y) to the nearest wall cell (edge), capped at search."""
        best = search
        c0, r0 = int((x - self.x0) / RES), int((y - self.y0) / RES)
        n = int(search / RES) + 2
        for r in range(max(0, r0 - n), min(self.h, r0 + n + 1)):
            for c in range(max(0, c0 - n), min(self.w, c0 + n + 1)):
                if self.px[r][c] != WALL:
                    continue
                xa, ya = self.x0 + c * RES, self.y0 + r * RES
                dx = max(xa - x, 0.0, x - (xa + RES))
                dy = max(ya - y, 0.0, y - (ya + RES))
                best = min(best, math.hypot(dx, dy))
        return best

    def free_at(self, x, y):
        c, r = int((x - self.x0) / RES), int((y - self.y0) / RES)
        return 0 <= c < self.w and 0 <= r < self.h and self.px[r][c] == FREE

    def write(self, stem):
        with open(stem + ".pgm", "wb") as f:
            f.write(b"P5\n# flydar-sim world %s, %.3f m/pix\n%d %d\n255\n" % (os.path.basename(stem).encode(), RES, self.w, self.h))
            for r in reversed(range(self.h)):  # the image's top row is the map's last row
                f.write(bytes(self.px[r]))
        with open(stem + ".yaml", "w") as f:
            f.write("image: %s.pgm\nresolution: %.3f\norigin: [%.3f, %.3f, 0.0]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n" % (os.path.basename(stem), RES, self.x0, self.y0))


def fillet_path(points, radius, step=0.05):
    """Polyline with circular fillets at interior vertices, sampled every `step` metres."""
    out = [points[0]]

    def add_line(a, b):
        d = math.dist(a, b)
        n = max(1, int(d / step))
        for i in range(1, n + 1):
            out.append((a[0] + (b[0] - a[0]) * i / n, a[1] + (b[1] - a[1]) * i / n))

    cur = points[0]
    for i in range(1, len(points) - 1):
        p, q, r = points[i - 1], points[i], points[i + 1]
        a = ((q[0] - p[0]) / math.dist(p, q), (q[1] - p[1]) / math.dist(p, q))
        b = ((r[0] - q[0]) / math.dist(q, r), (r[1] - q[1]) / math.dist(q, r))
        turn = math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1])
        if abs(turn) < 1e-6:
            continue
        d = radius * math.tan(abs(turn) / 2)
        t1 = (q[0] - a[0] * d, q[1] - a[1] * d)
        add_line(cur, t1)
        side = 1 if turn > 0 else -1  # left turn: centre on the left
        centre = (t1[0] - a[1] * radius * side, t1[1] + a[0] * radius * side)
        start = math.atan2(t1[1] - centre[1], t1[0] - centre[0])
        n = max(2, int(abs(turn) * radius / step))
        for k in range(1, n + 1):
            ang = start + turn * k / n
            out.append((centre[0] + radius * math.cos(ang), centre[1] + radius * math.sin(ang)))
        cur = out[-1]
    add_line(cur, points[-1])
    return out


def timed(samples, speed, accel=0.2, every=0.25):
    """Times along the samples for a trapezoidal speed profile; keeps a point every `every` m."""
    s = [0.0]
    for a, b in zip(samples, samples[1:]):
        s.append(s[-1] + math.dist(a, b))
    total = s[-1]
    ramp = speed * speed / (2 * accel)

    def t_of(x):  # time to reach arc length x
        if total < 2 * ramp:
            raise ValueError("path too short for its speed ramps")
        if x < ramp:
            return math.sqrt(2 * x / accel)
        t_ramp = speed / accel
        if x <= total - ramp:
            return t_ramp + (x - ramp) / speed
        rem = total - x
        return 2 * t_ramp + (total - 2 * ramp) / speed - math.sqrt(2 * rem / accel)

    rows, last = [], -1.0
    for (x, y), d in zip(samples, s):
        if d - last >= every or d == total or d == 0.0:
            rows.append((t_of(d), x, y))
            last = d
    return rows


def check(grid, rows, clearance, max_speed):
    for t, x, y in rows:
        assert grid.free_at(x, y), "path leaves free space at (%.2f, %.2f)" % (x, y)
        c = grid.clearance(x, y, clearance + 0.5)
        assert c >= clearance, "path within %.2f m of a wall at (%.2f, %.2f)" % (c, x, y)
    for (t0, x0, y0), (t1, x1, y1) in zip(rows, rows[1:]):
        v = math.hypot(x1 - x0, y1 - y0) / (t1 - t0)
        assert v <= max_speed, "speed %.2f m/s at t = %.1f" % (v, t0)


def write_path(stem, rows, comment):
    with open(stem + "_path.csv", "w") as f:
        f.write("# %s\n" % comment)
        f.write("t_s,x_m,y_m\n")
        for t, x, y in rows:
            f.write("%.3f,%.3f,%.3f\n" % (t, x, y))


def lab(here):
    g = Grid(-0.5, -0.5, 9.0, 7.0)
    g.rect(-0.2, -0.2, 8.2, 6.2, WALL)       # outer walls, 0.2 m thick
    g.rect(0.0, 0.0, 8.0, 6.0, FREE)         # the 8 x 6 m flying area
    g.rect(3.0, 2.7, 4.2, 3.3, WALL)         # table 1.2 x 0.6 m
    g.rect(5.0, 2.8, 5.4, 3.2, WALL)         # pillar 0.4 x 0.4 m
    g.rect(0.5, 5.5, 2.5, 6.0, WALL)         # cabinet along the north wall
    g.rect(0.0, 2.6, 0.5, 3.2, WALL)         # crate against the west wall
    g.disc(7.4, 0.6, 0.25, WALL)             # bin
    stem = os.path.join(here, "lab")
    g.write(stem)
    loop = [(6.5, 1.5), (6.5, 4.5), (1.5, 4.5), (1.5, 1.5)]
    pts = [(1.5, 1.5)] + loop + loop[:3] + [(1.5, 2.5)]
    rows = timed(fillet_path(pts, 0.8), 0.35)
    check(g, rows, 0.7, 0.45)
    write_path(stem, rows, "lab survey: two laps of a 5 x 3 m rectangle around the table and pillar, 0.35 m/s")


def office(here):
    g = Grid(-0.5, -0.5, 37.0, 25.0)
    t = 0.15  # interior wall thickness
    g.rect(-0.2, -0.2, 36.2, 24.2, WALL)
    g.rect(0.0, 0.0, 36.0, 24.0, FREE)
    # Corridor walls: ring corridor between 5 and 7.4 m from the outer walls, middle corridor x 16.8..19.2.
    for x in (5.0, 31.0):
        g.rect(x - t / 2, 5.0 - t / 2, x + t / 2, 19.0 + t / 2, WALL)
    for y in (5.0, 19.0):
        g.rect(5.0 - t / 2, y - t / 2, 31.0 + t / 2, y + t / 2, WALL)
    for x in (7.4, 16.8, 19.2, 28.6):
        g.rect(x - t / 2, 7.4 - t / 2, x + t / 2, 16.6 + t / 2, WALL)
    for y in (7.4, 16.6):
        g.rect(7.4 - t / 2, y - t / 2, 16.8 + t / 2, y + t / 2, WALL)
        g.rect(19.2 - t / 2, y - t / 2, 28.6 + t / 2, y + t / 2, WALL)
    # Openings where corridors meet the ring.
    g.rect(5.0 + t, 5.0 + t, 31.0 - t, 7.4 - t, FREE)
    g.rect(5.0 + t, 16.6 + t, 31.0 - t, 19.0 - t, FREE)
    g.rect(5.0 + t, 5.0 + t, 7.4 - t, 19.0 - t, FREE)
    g.rect(28.6 + t, 5.0 + t, 31.0 - t, 19.0 - t, FREE)
    g.rect(16.8 + t, 7.4 - t, 19.2 - t, 16.6 + t, FREE)
    # Room partitions in the outer bands and central blocks.
    for x in (6.0, 12.0, 18.0, 24.0, 30.0):
        g.rect(x - t / 2, 0.0, x + t / 2, 5.0, WALL)
        g.rect(x - t / 2, 19.0, x + t / 2, 24.0, WALL)
    for y in (12.0,):
        g.rect(0.0, y - t / 2, 5.0, y + t / 2, WALL)
        g.rect(31.0, y - t / 2, 36.0, y + t / 2, WALL)
    for x in (12.1, 23.9):
        g.rect(x - t / 2, 7.4, x + t / 2, 16.6, WALL)
    g.rect(7.4, 12.0 - t / 2, 16.8, 12.0 + t / 2, WALL)
    g.rect(19.2, 12.0 - t / 2, 28.6, 12.0 + t / 2, WALL)
    # Doors (1 m) from rooms onto the corridors.
    for x in (3.0, 9.0, 15.0, 21.0, 27.0, 33.5):
        g.rect(x - 0.5, 5.0 - t, x + 0.5, 5.0 + t, FREE)
        g.rect(x - 0.5, 19.0 - t, x + 0.5, 19.0 + t, FREE)
    for y in (9.0, 15.0):
        g.rect(5.0 - t, y - 0.5, 5.0 + t, y + 0.5, FREE)
        g.rect(31.0 - t, y - 0.5, 31.0 + t, y + 0.5, FREE)
    for x in (10.0, 14.5, 21.5, 26.0):
        g.rect(x - 0.5, 7.4 - t, x + 0.5, 7.4 + t, FREE)
        g.rect(x - 0.5, 16.6 - t, x + 0.5, 16.6 + t, FREE)
    for y in (9.7, 14.3):
        g.rect(16.8 - t, y - 0.5, 16.8 + t, y + 0.5, FREE)
        g.rect(19.2 - t, y - 0.5, 19.2 + t, y + 0.5, FREE)
    # A few columns and cabinets in rooms.
    for (x, y) in ((2.5, 2.5), (33.5, 21.5), (9.5, 21.5), (26.5, 2.0)):
        g.rect(x - 0.3, y - 0.3, x + 0.3, y + 0.3, WALL)
    stem = os.path.join(here, "office")
    g.write(stem)
    pts = [(6.2, 6.2), (29.8, 6.2), (29.8, 17.8), (6.2, 17.8), (6.2, 6.2), (18.0, 6.2), (18.0, 17.8),
           (29.8, 17.8), (29.8, 6.2), (18.0, 6.2)]
    rows = timed(fillet_path(pts, 0.8), 0.45)
    check(g, rows, 0.7, 0.48)
    write_path(stem, rows, "office survey: the ring corridor, then the right-hand loop through the middle corridor, 0.45 m/s")


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    lab(here)
    office(here)
