#!/usr/bin/env python3
"""Writes the bench's own scenarios (ROS map_server maps + scenario files, the ../shared/scenarios format).

    python3 make_scenarios.py OUT_DIR

The maps are drawn from rectangles and discs at 2.5 cm, the planner's grid, so that they are exact and small in
the repository (this script) while the images (up to 1.6 MB) are build outputs. Each is a kind of place the
planner is judged on beyond the paper's three: a start facing away from the goal, a warehouse of shelves, a maze,
a field of pillars, a zig-zag corridor, and a long route through warehouse aisles.
"""
import math
import os
import random
import sys

RES = 0.025
FREE, OCCUPIED = 254, 0


class Map:
    def __init__(self, width_m, height_m):
        self.w = int(round(width_m / RES))
        self.h = int(round(height_m / RES))
        self.rows = [bytearray([FREE]) * self.w for _ in range(self.h)]  # row j = y from the bottom
        self.box(0, 0, width_m, 0.1)
        self.box(0, height_m - 0.1, width_m, height_m)
        self.box(0, 0, 0.1, height_m)
        self.box(width_m - 0.1, 0, width_m, height_m)

    def box(self, x0, y0, x1, y1):
        i0, i1 = max(0, int(round(x0 / RES))), min(self.w, int(round(x1 / RES)))
        for j in range(max(0, int(round(y0 / RES))), min(self.h, int(round(y1 / RES)))):
            self.rows[j][i0:i1] = bytes([OCCUPIED]) * max(0, i1 - i0)

    def disc(self, cx, cy, r):
        for j in range(max(0, int((cy - r) / RES)), min(self.h, int((cy + r) / RES) + 1)):
            y = (j + 0.5) * RES - cy
            if abs(y) > r:
                continue
            half = math.sqrt(r * r - y * y)
            i0, i1 = max(0, int(round((cx - half) / RES))), min(self.w, int(round((cx + half) / RES)))
            self.rows[j][i0:i1] = bytes([OCCUPIED]) * max(0, i1 - i0)

    def write(self, out_dir, name, comment, start, goal):
        pgm = os.path.join(out_dir, f"{name}.pgm")
        tmp = pgm + ".tmp"
        with open(tmp, "wb") as f:
            f.write(f"P5\n{self.w} {self.h}\n255\n".encode())
            for row in reversed(self.rows):  # PGM row 0 is the top of the map
                f.write(row)
        os.replace(tmp, pgm)
        write_text(os.path.join(out_dir, f"{name}.map.yaml"),
                   f"image: {name}.pgm\nresolution: {RES}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
        write_text(os.path.join(out_dir, f"{name}.scenario.yaml"),
                   f"# {comment}\nname: {name}\nmap: {name}.map.yaml\n"
                   f"start: {{x: {start[0]}, y: {start[1]}, theta: {start[2]}}}\n"
                   f"goal: {{x: {goal[0]}, y: {goal[1]}, radius: 0.5}}\ntime_limit_s: 10.0\n")


def write_text(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def facing_away(out):
    m = Map(16, 10)
    m.box(7.0, 6.5, 8.0, 10)  # two boxes the turn and the run must avoid
    m.box(9.5, 0, 10.5, 3.5)
    m.write(out, "facing_away", "Start facing away from the goal, 2.5 m from the wall behind it.", (3.0, 5.0, 3.14159),
            (13.5, 5.0))


def warehouse(out):
    m = Map(24, 16)
    # Shelf rows 0.8 m deep with 1.6 m aisles; each row is cut by one cross aisle, at alternating places.
    for k, y in enumerate([2.4 + 2.4 * n for n in range(5)]):
        gap = 6.0 if k % 2 == 0 else 16.0
        m.box(2.5, y, gap, y + 0.8)
        m.box(gap + 1.8, y, 21.5, y + 0.8)
    m.write(out, "warehouse", "Shelf rows with 1.6 m aisles; cross aisles alternate between the rows.", (1.2, 1.2, 0.0),
            (22.5, 14.8))


def maze(out):
    cells, size, wall = 7, 2.2, 0.2
    m = Map(cells * size + wall, cells * size + wall)
    rng = random.Random(7)
    seen, stack, open_walls = {(0, 0)}, [(0, 0)], set()
    while stack:  # depth-first maze: every cell reachable, one way between any two
        c = stack[-1]
        nxt = [(c[0] + dx, c[1] + dy) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
               if 0 <= c[0] + dx < cells and 0 <= c[1] + dy < cells and (c[0] + dx, c[1] + dy) not in seen]
        if not nxt:
            stack.pop()
            continue
        n = rng.choice(nxt)
        open_walls.add(frozenset((c, n)))
        seen.add(n)
        stack.append(n)
    for i in range(cells):
        for j in range(cells):
            x, y = i * size, j * size
            if i + 1 < cells and frozenset(((i, j), (i + 1, j))) not in open_walls:
                m.box(x + size, y, x + size + wall, y + size + wall)
            if j + 1 < cells and frozenset(((i, j), (i, j + 1))) not in open_walls:
                m.box(x, y + size, x + size + wall, y + size + wall)
    c = size / 2 + wall / 2
    m.write(out, "maze", "A 7 x 7 maze of 2.2 m cells (2 m corridors), one way through.", (c, c, 0.0),
            (round(c + (cells - 1) * size, 3), round(c + (cells - 1) * size, 3)))


def pillars(out):
    m = Map(20, 12)
    rng = random.Random(3)
    for i in range(8):
        for j in range(5):
            cx, cy = 3.2 + 1.9 * i + rng.uniform(-0.4, 0.4), 1.6 + 2.2 * j + rng.uniform(-0.4, 0.4)
            m.disc(cx, cy, rng.uniform(0.2, 0.4))
    m.write(out, "pillars", "A field of 40 pillars (0.2-0.4 m radius) on a jittered 1.9 x 2.2 m grid.", (1.2, 6.0, 0.0),
            (18.8, 6.0))


def zigzag(out):
    m = Map(20, 8)
    for k, x in enumerate([3.5 + 3.2 * n for n in range(5)]):  # walls from alternate sides, 1.6 m openings
        if k % 2 == 0:
            m.box(x, 1.6, x + 0.3, 8)
        else:
            m.box(x, 0, x + 0.3, 6.4)
    m.write(out, "zigzag", "A zig-zag corridor: five walls from alternate sides leave 1.6 m openings.", (1.5, 4.0, 0.0),
            (18.5, 4.0))


def long_aisles(out):
    m = Map(64, 20)
    # Racks 1 m wide along y, 2 m aisles, a main aisle along each end and a 1.6 m cross aisle in the middle.
    for k in range(19):
        x = 4.0 + 3.0 * k
        m.box(x, 3.0, x + 1.0, 9.2)
        m.box(x, 10.8, x + 1.0, 17.0)
    for x, y in [(12.3, 1.4), (27.4, 18.4), (38.6, 1.8), (50.2, 1.6)]:  # pallets left in the main aisles
        m.box(x, y, x + 0.8, y + 0.8)
    m.write(out, "long_aisles", "Warehouse racks, 64 x 20 m: over 60 m of main and cross aisles from corner to corner.",
            (2.0, 1.5, 0.0), (62.0, 18.5))


def site(out, size_m, name, seed):
    """A storage site of any size at one obstacle density: 4 m main aisles around 24 m blocks of shelf rows
    (1 m deep, 2.5 m aisles, 8 m runs with 2 m gaps), and boxes scattered in the main aisles."""
    m = Map(size_m, size_m)
    rng = random.Random(seed)
    block, main = 24.0, 4.0
    starts = [main / 2 + block * k for k in range(int(size_m // block) + 1)]
    for bx in starts:
        for by in starts:
            x1, y1 = min(bx + block - main, size_m - main / 2), min(by + block - main, size_m - main / 2)
            if x1 - bx < 6 or y1 - by < 4:
                continue
            y = by + 1.0
            while y + 1.0 <= y1 - 0.5:
                x = bx + 1.0 + (1.0 if int(y) % 2 else 0.0)
                while x + 2.0 <= x1 - 0.5:
                    m.box(x, y, min(x + 8.0, x1 - 0.5), y + 1.0)
                    x += 10.0
                y += 3.5
    # Boxes in the main aisles, 0.5-1.0 m, one per 60 m^2 of aisle, never closer than 1.4 m to another
    # obstacle's side so that the aisle stays passable.
    lines = [b - main / 2 for b in starts if b - main / 2 < size_m]
    placed = []
    aisle_area = 2 * len(lines) * size_m * main
    for _ in range(int(aisle_area / 60)):
        a = rng.choice(lines) + rng.uniform(0.6, main - 0.6)
        b = rng.uniform(3.0, size_m - 3.0)
        x, y = (a, b) if rng.random() < 0.5 else (b, a)
        side = rng.uniform(0.5, 1.0)
        if any(abs(x - px) < 2.4 and abs(y - py) < 2.4 for px, py in placed):
            continue
        if x < 0.5 or y < 0.5 or x + side > size_m - 0.5 or y + side > size_m - 0.5:
            continue
        placed.append((x, y))
        m.box(x, y, x + side, y + side)
    far = size_m - 1.2
    m.write(out, name, f"A {size_m:g} x {size_m:g} m storage site: shelf rows in 24 m blocks, 4 m main aisles with "
            "scattered boxes; start and goal in opposite corners.", (1.2, 1.2, 0.0), (far, far))


if __name__ == "__main__":
    out_dir = sys.argv[1]
    os.makedirs(out_dir, exist_ok=True)
    for make in (facing_away, warehouse, maze, pillars, zigzag, long_aisles):
        make(out_dir)
    # The big-map pair: 100 m (4000 x 4000 cells, 16 M) and the same density on 20 m, for the first-solution
    # ratio. They are not in the anytime set: the big one is the scale benchmark's and the node-set test's.
    big = os.path.join(out_dir, "large")
    os.makedirs(big, exist_ok=True)
    site(big, 100.0, "site_100m", 1)
    site(big, 20.0, "site_20m", 1)
