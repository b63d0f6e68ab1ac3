"""Pictures for `render_mode="rgb_array"`: the render data the JS views draw (the flat array of
`RustEnv.render()`, read by the field names of its Rust layout), rasterised with numpy alone into
an H x W x 3 uint8 array. Discs for bodies and lights, thick lines for links, cells for the grid
games; a metre grid fixed to the world, so a robot that moves shows against it."""

import json

import numpy as np

HEIGHT, WIDTH = 240, 320
BACKGROUND = (245, 245, 240)
GRID = (215, 215, 210)
BODY = (40, 110, 180)
HEAD = (200, 70, 40)
LIGHT = (240, 190, 30)
PEG = (120, 120, 120)
WALL = (60, 60, 60)
GOAL = (60, 170, 80)
FOOD = (220, 50, 50)


class Canvas:
    """An RGB picture with a world-to-pixel transform (metres, y up) for the physics robots."""

    def __init__(self, height=HEIGHT, width=WIDTH):
        self.pixels = np.empty((height, width, 3), dtype=np.uint8)
        self.pixels[:] = BACKGROUND
        self.y, self.x = np.mgrid[0:height, 0:width].astype(np.float32) + 0.5
        self.centre, self.scale = (0.0, 0.0), 1.0

    def look_at(self, x, y, metres_across):
        """Centres the view on (x, y), `metres_across` wide, and draws the metre grid."""
        self.centre, self.scale = (x, y), self.pixels.shape[1] / metres_across
        height, width = self.pixels.shape[:2]
        half_w, half_h = width / 2 / self.scale, height / 2 / self.scale
        step = 1.0 if metres_across > 4 else 0.1
        for gx in np.arange(np.floor((x - half_w) / step), np.ceil((x + half_w) / step) + 1):
            px, _ = self.to_pixels(gx * step, y)
            self.line_px(px, 0, px, height, 1.0, GRID)
        for gy in np.arange(np.floor((y - half_h) / step), np.ceil((y + half_h) / step) + 1):
            _, py = self.to_pixels(x, gy * step)
            self.line_px(0, py, width, py, 1.0, GRID)

    def to_pixels(self, x, y):
        height, width = self.pixels.shape[:2]
        return (
            width / 2 + (x - self.centre[0]) * self.scale,
            height / 2 - (y - self.centre[1]) * self.scale,
        )

    def disc(self, x, y, radius, colour):
        """A disc at world (x, y), `radius` metres."""
        px, py = self.to_pixels(x, y)
        r = max(radius * self.scale, 1.5)
        self.pixels[(self.x - px) ** 2 + (self.y - py) ** 2 <= r * r] = colour

    def line(self, x0, y0, x1, y1, width, colour):
        """A segment between world points, `width` metres thick."""
        a, b = self.to_pixels(x0, y0), self.to_pixels(x1, y1)
        self.line_px(*a, *b, max(width * self.scale, 1.5), colour)

    def line_px(self, x0, y0, x1, y1, width, colour):
        dx, dy = x1 - x0, y1 - y0
        length2 = dx * dx + dy * dy
        t = 0.0 if length2 == 0 else ((self.x - x0) * dx + (self.y - y0) * dy) / length2
        t = np.clip(t, 0.0, 1.0)
        near = (self.x - x0 - t * dx) ** 2 + (self.y - y0 - t * dy) ** 2 <= (width / 2) ** 2
        self.pixels[near] = colour

    def cells(self, codes, colours):
        """A grid of cells filling the picture, each drawn in `colours[code]`."""
        rows, cols = codes.shape
        height, width = self.pixels.shape[:2]
        row = np.minimum((self.y * rows / height).astype(int), rows - 1)
        col = np.minimum((self.x * cols / width).astype(int), cols - 1)
        palette = np.array(colours, dtype=np.uint8)
        self.pixels[:] = palette[np.clip(codes[row, col], 0, len(colours) - 1)]


class Records:
    """Named access to a flat render array by its Rust layout (`{record: {fields, length}}`)."""

    def __init__(self, data, layout):
        self.data, self.layout = np.asarray(data, dtype=np.float64), layout

    def length(self, record):
        return self.layout[record]["length"]

    def get(self, record, field, start=0, index=0):
        """Field `field` of the `index`-th `record` of those starting at `start`."""
        return float(self.data[start + index * self.length(record)
                               + self.layout[record]["fields"][field]])


def _chain(canvas, rec, record, start, count):
    """Bodies in a row (x, y, angle each), head first: links between, discs on the centres."""
    points = [(rec.get(record, "x", start, i), rec.get(record, "y", start, i)) for i in range(count)]
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        canvas.line(x0, y0, x1, y1, 0.02 if record == "segment" else 0.1, BODY)
    radius = 0.03 if record == "segment" else 0.15
    for i, (x, y) in enumerate(points):
        canvas.disc(x, y, radius, HEAD if i == 0 else BODY)
    return points


def _bodies(canvas, rec, record, metres_across):
    count = len(rec.data) // rec.length(record)
    xs = [rec.get(record, "x", 0, i) for i in range(count)]
    ys = [rec.get(record, "y", 0, i) for i in range(count)]
    canvas.look_at(float(np.mean(xs)), float(np.mean(ys)), metres_across)
    _chain(canvas, rec, record, 0, count)


def _light_snake(canvas, rec, scene):
    links, pegs = int(rec.get("header", "links")), int(rec.get("header", "pegs"))
    start = rec.length("header")
    xs = [rec.get("link", "x", start, i) for i in range(links)]
    ys = [rec.get("link", "y", start, i) for i in range(links)]
    light = (rec.get("header", "light_x"), rec.get("header", "light_y"))
    canvas.look_at(float(np.mean(xs)), float(np.mean(ys)), 1.5)
    canvas.disc(*light, 0.03, LIGHT)
    peg_start = start + links * rec.length("link")
    for i in range(pegs):
        x, y = rec.get("peg", "x", peg_start, i), rec.get("peg", "y", peg_start, i)
        canvas.disc(x, y, rec.get("peg", "radius", peg_start, i), PEG)
    for i in range(links):
        x, y, angle = (rec.get("link", f, start, i) for f in ("x", "y", "angle"))
        half = rec.get("link", "length", start, i) / 2
        dx, dy = half * np.cos(angle), half * np.sin(angle)
        width = rec.get("link", "width", start, i)
        canvas.line(x - dx, y - dy, x + dx, y + dy, width, HEAD if i == 0 else BODY)


def _snake(canvas, rec, scene):
    rows, cols = int(rec.get("board", "rows")), int(rec.get("board", "cols"))
    codes = rec.data[rec.length("board"):].astype(int).reshape(rows, cols)
    # 0 empty, 1 food, 2 obstacle, 3 the head, 4.. the body.
    codes = np.where(codes > 3, 4, codes)
    canvas.cells(codes, [BACKGROUND, FOOD, WALL, HEAD, BODY])


def _maze(canvas, rec, scene):
    rows, cols = int(scene[0]), int(scene[1])
    codes = np.asarray(scene[2:], dtype=int).reshape(rows, cols)
    codes[int(rec.get("pose", "row")), int(rec.get("pose", "col"))] = 3
    canvas.cells(codes, [BACKGROUND, WALL, GOAL, HEAD])


def _cartpole(canvas, rec, scene):
    x, theta = rec.get("state", "x"), rec.get("state", "theta")
    canvas.look_at(0.0, 0.5, 6.0)
    canvas.line(x - 0.25, 0.0, x + 0.25, 0.0, 0.15, BODY)
    canvas.line(x, 0.0, x + np.sin(theta), np.cos(theta), 0.05, HEAD)


def _pendulum(canvas, rec, scene):
    theta = rec.get("state", "theta")
    canvas.look_at(0.0, 0.0, 3.0)
    canvas.line(0.0, 0.0, np.sin(theta), np.cos(theta), 0.08, HEAD)
    canvas.disc(0.0, 0.0, 0.05, BODY)


_DRAW = {
    "maze": _maze,
    "light-snake": _light_snake,
    "snake": _snake,
    "crawler": lambda canvas, rec, scene: _bodies(canvas, rec, "module", 8.0),
    "serpent": lambda canvas, rec, scene: _bodies(canvas, rec, "segment", 1.2),
    "cartpole": _cartpole,
    "pendulum": _pendulum,
}


class Renderer:
    """Draws one Rust environment (`RustEnv`) as it is now."""

    def __init__(self, env):
        self.env, self.name = env, env.name()
        self.layout = json.loads(env.render_layout())
        self.scene = np.asarray(env.scene(), dtype=np.float64)

    def rgb_array(self):
        canvas = Canvas()
        _DRAW[self.name](canvas, Records(self.env.render(), self.layout), self.scene)
        return canvas.pixels
