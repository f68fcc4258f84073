#!/usr/bin/python3
"""Pictures of a phase-field run as the paper shows its experiments,
rendered headless from the run's VTU series (meshio reads, matplotlib draws).

    pictures.py RUN_DIR [--views side,bottom,kymograph,movie] [--time T]
                        [--out DIR] [--attenuation L] [--pixel P]

Views (PNG into RUN_DIR/pictures, or --out):

side       side view, the paper's bright-field images (Fig. 1c, 2f, 2i):
           light through the tissue, I = exp(-T/L), T(x, z) = int phi dy
           along the line of sight (the projected tissue thickness), L the
           attenuation length (--attenuation, µm; default R0); the plates
           as dark bands.
bottom     bottom view, the paper's fluorescence images (Fig. 1d, 2b, 3a):
           the tissue on the bottom plate (foot and film) in blue, on the top
           plate in red (the paper's colours for the two focal planes), over
           the bridge's outline (phi integrated across the gap) in grey.
kymograph  the equator z = 0 of the side view and the bottom plate of the
           bottom view over time, with R1(t) and R_film(t) of
           timeseries.csv drawn over them.
movie      side and bottom view of every output as PNG frames and an mp4
           (Debian's ffmpeg).

side and bottom are drawn at --time (default: the last output; the output
nearest to it). Each PNG comes with the extent of its image in µm in
pictures.json, so a picture can be measured.

Runs: axisymmetric (r, z), planar 2D (x, z; the slab's depth is --depth) and
3D (sampled on a grid of --pixel); Output/Format = vtu.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import livebridge_io as lio  # noqa: E402

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

VIEWS = ("side", "bottom", "kymograph", "movie")


class PictureError(Exception):
    pass


# ---------------------------------------------------------------------------
# Reading the series


def read_pvd(path):
    """[(t, file)] of a .pvd collection, file relative to its folder."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        raise PictureError("%s: %s" % (path, e))
    entries = [(float(d.get("timestep")), d.get("file"))
               for d in root.iter("DataSet")]
    if not entries:
        raise PictureError("%s: no data sets" % path)
    return entries


def read_vtu_pieces(path):
    """Points and cells of a .vtu or of every piece of a .pvtu, with the
    point data: (points (n, 3), [cell blocks (type, connectivity)],
    {name: values})."""
    import meshio
    folder = os.path.dirname(path)
    if path.endswith(".pvtu"):
        try:
            root = ET.parse(path).getroot()
        except (OSError, ET.ParseError) as e:
            raise PictureError("%s: %s" % (path, e))
        pieces = [os.path.join(folder, p.get("Source"))
                  for p in root.iter("Piece")]
    else:
        pieces = [path]
    points, cells, data, offset = [], [], {}, 0
    for piece in pieces:
        try:
            mesh = meshio.read(piece)
        except Exception as e:  # meshio raises many kinds
            raise PictureError("%s: cannot read (%s)" % (piece, e))
        points.append(mesh.points)
        for block in mesh.cells:
            cells.append((block.type, block.data + offset))
        for name, values in mesh.point_data.items():
            data.setdefault(name, []).append(values)
        offset += len(mesh.points)
    return (np.vstack(points), cells,
            {k: np.concatenate(v) for k, v in data.items()})


class Field:
    """phi of one solution file on the (r or x, z) plane or in 3D."""

    def __init__(self, path, dimension):
        self.points, cells, data = read_vtu_pieces(path)
        if "phi" not in data:
            raise PictureError("%s: no field phi" % path)
        self.phi = np.clip(np.asarray(data["phi"], float).ravel(), 0, 1)
        self.dimension = dimension
        # one point per vertex (deal.II writes each cell's own copy); phi is
        # continuous, so a Delaunay triangulation of the vertices
        # interpolates it (the mesh's hanging nodes would make its own
        # cells a non-conforming triangulation)
        xyz = self.points[:, :dimension]
        scale = max(float(np.ptp(xyz)), 1.0) * 1e-9
        _, first = np.unique(np.round(xyz / scale), axis=0, return_index=True)
        from scipy.interpolate import LinearNDInterpolator
        self._interp = LinearNDInterpolator(xyz[first], self.phi[first],
                                            fill_value=0.0)

    def __call__(self, *coords):
        """phi at the points given by coordinate arrays (0 outside)."""
        shape = np.shape(coords[0])
        points = np.stack([np.ravel(np.broadcast_to(c, shape))
                           for c in coords], axis=-1)
        return self._interp(points).reshape(shape)


class FilmSeries:
    """rho of the film on one plate over time (film_bottom/film_top.pvd):
    a radial line rho(r) or a plate surface rho(x, y)."""

    def __init__(self, run_dir, name):
        path = os.path.join(run_dir, name + ".pvd")
        self.entries = read_pvd(path) if os.path.isfile(path) else []
        self.run_dir = run_dir

    def at(self, t):
        """(kind, data) of the film at the output nearest to t, or None:
        ("radial", (r, rho)) or ("planar", (x, y, rho))."""
        if not self.entries:
            return None
        tf, file = min(self.entries, key=lambda e: abs(e[0] - t))
        if abs(tf - t) > 1e-6 * max(1.0, abs(t)):
            return None
        points, _, data = read_vtu_pieces(os.path.join(self.run_dir, file))
        rho = np.asarray(data["film_density"], float).ravel()
        # the radial film is a line (r along x), the planar one a surface
        planar = len(np.unique(points[:, 0])) > 1 and \
            len(np.unique(points[:, 1])) > 1
        if planar:
            return "planar", (points[:, 0], points[:, 1], rho)
        order = np.argsort(points[:, 0])
        return "radial", (points[order, 0], rho[order])


def film_image(film, X, Y):
    """rho of a film (FilmSeries.at) on the grid X, Y (0 where none)."""
    if film is None:
        return np.zeros_like(X)
    kind, data = film
    if kind == "radial":
        r, rho = data
        return np.interp(np.hypot(X, Y), r, rho, right=0.0)
    x, y, rho = data
    from scipy.interpolate import griddata
    return griddata((x, y), rho, (X, Y), method="linear", fill_value=0.0)


# ---------------------------------------------------------------------------
# The scene


class Scene:
    """A run's solution series and the geometry the views need."""

    def __init__(self, run_dir, pixel=None, depth=None):
        self.dir = run_dir
        self.run = lio.Run(run_dir)
        prm = self.run.parameters
        if prm.get("Output/Format") != "vtu":
            raise PictureError(
                "%s: Output/Format = %s; the pictures read the VTU series "
                "(Output/Format = vtu)" % (run_dir, prm.get("Output/Format")))
        pvd = os.path.join(run_dir, "solution.pvd")
        if not os.path.isfile(pvd):
            raise PictureError("%s: no solution.pvd (a phase-field run "
                               "writes one)" % run_dir)
        self.entries = read_pvd(pvd)
        self.dimension = prm.get("Geometry/Dimension", int)
        self.axisymmetric = (self.dimension == 2 and
                             prm.get("Geometry/Coordinates")
                             == "axisymmetric")
        summary = self.run.summary
        self.b = float(summary["b_um"])
        self.R0 = float(summary["R0_um"])
        self.series = self.run.series
        first = Field(os.path.join(run_dir, self.entries[0][1]),
                      self.dimension)
        pts = first.points
        # the half-width the pictures show: the mesh's radial extent
        self.half_width = float(np.max(np.abs(pts[:, 0])))
        self.z_axis = 1 if self.dimension == 2 else 2
        # 3D samples the volume (pixels^3 points): a coarser default
        self.pixel = pixel or max(
            self.half_width / (300.0 if self.dimension == 2 else 80.0), 0.25)
        self.depth = depth or 2 * self.half_width
        self.films = [FilmSeries(run_dir, "film_bottom"),
                      FilmSeries(run_dir, "film_top")]

    def plate_half_width(self, t=None):
        """Half-width of the bottom view [µm]: the domain's, or 15 % beyond
        the farther film front (at time t; None: at any time)."""
        s = self.series
        fronts = [0.0]
        for column in ("R_film_bottom_um", "R_film_top_um"):
            if column in s:
                values = s[column] if t is None else \
                    s[column][np.abs(s["t_h"] - t) <= 1e-9 * max(1, t)]
                values = values[np.isfinite(values)]
                if len(values):
                    fronts.append(float(values.max()))
        return max(self.half_width, 1.15 * max(fronts))

    def field(self, index):
        return Field(os.path.join(self.dir, self.entries[index][1]),
                     self.dimension)

    def nearest(self, t):
        if t is None:
            return len(self.entries) - 1
        return int(np.argmin([abs(e[0] - t) for e in self.entries]))

    def gap_at(self, t):
        """The plate gap at time t [µm] (moving plates: timeseries)."""
        s = self.series
        if "gap_um" in s:
            return float(np.interp(t, s["t_h"], s["gap_um"]))
        return self.b

    def extent(self, gap):
        """The side view's (x0, x1, z0, z1) [µm]: the domain's width, the
        gap and a band of 8 % of it for each plate."""
        w = self.half_width
        band = 0.08 * gap + 4 * self.pixel
        return (-w, w, -gap / 2 - band, gap / 2 + band)


def projected_thickness(scene, phi, xs, zs):
    """T(x, z) = int phi dy along the line of sight [µm] on the grid xs, zs."""
    px = scene.pixel
    if scene.axisymmetric:
        # phi(r, z) row by row; T(x, z) = 2 int_0^Y phi(sqrt(x^2 + y^2), z)
        r = np.arange(0.0, scene.half_width + px, px)
        ys = np.arange(0.5 * px, scene.half_width, px)
        X, Yy = np.meshgrid(np.abs(xs), ys, indexing="ij")
        rr = np.hypot(X, Yy)
        T = np.zeros((len(zs), len(xs)))
        for k, z in enumerate(zs):
            row = phi(r, np.full_like(r, z))
            if not np.any(row > 0):
                continue
            T[k] = 2 * px * np.interp(rr, r, row, right=0.0).sum(axis=1)
        return T
    if scene.dimension == 2:
        X, Z = np.meshgrid(xs, zs)
        return scene.depth * phi(X, Z)
    # 3D: a grid through the whole depth
    ys = np.arange(-scene.half_width + 0.5 * px, scene.half_width, px)
    X, Yy, Z = np.meshgrid(xs, ys, zs, indexing="ij")
    return px * phi(X, Yy, Z).sum(axis=1).T


def plate_view(scene, phi, index, xs):
    """(bottom, top, outline) on the plate grid xs x xs: the tissue on each
    plate (foot phi at the plate, film rho) and phi integrated across the
    gap over the gap (0..1)."""
    t = scene.entries[index][0]
    gap = scene.gap_at(t)
    X, Y = np.meshgrid(xs, xs)
    px = scene.pixel
    zs = np.linspace(-gap / 2, gap / 2, 41)
    planes = []
    if scene.dimension == 2:
        coord = np.hypot(X, Y) if scene.axisymmetric else np.abs(X)
        r = np.arange(0.0, scene.half_width + px, px)
        columns = np.array([phi(r, np.full_like(r, z)) for z in zs])
        for z in (zs[0] + 0.5 * px, zs[-1] - 0.5 * px):
            planes.append(np.interp(coord, r, phi(r, np.full_like(r, z)),
                                    right=0.0))
        outline = np.interp(coord, r, columns.mean(axis=0), right=0.0)
    else:
        for z in (zs[0] + 0.5 * px, zs[-1] - 0.5 * px):
            planes.append(phi(X, Y, np.full_like(X, z)))
        outline = np.mean([phi(X, Y, np.full_like(X, z)) for z in zs[::4]],
                          axis=0)
    feet = [np.clip(p, 0, 1) for p in planes]
    films = [film_image(f.at(t), X, Y) for f in scene.films]
    bottom = np.maximum(feet[0], films[0])
    top = np.maximum(feet[1], films[1])
    return bottom, top, np.clip(outline, 0, 1)


def plate_line(scene, phi, index, xs):
    """The tissue on the bottom plate (foot and film) along the line y = 0
    of the bottom view."""
    t = scene.entries[index][0]
    gap = scene.gap_at(t)
    z = -gap / 2 + 0.5 * scene.pixel
    zeros = np.zeros_like(xs)
    if scene.dimension == 2:
        foot = phi(np.abs(xs), np.full_like(xs, z))
    else:
        foot = phi(xs, zeros, np.full_like(xs, z))
    film = film_image(scene.films[0].at(t), xs, zeros)
    return np.maximum(np.clip(foot, 0, 1), film)


# ---------------------------------------------------------------------------
# Drawing


def scale_bar(ax, extent, length=100.0, colour="white"):
    x0, x1, y0, y1 = extent
    if length > 0.6 * (x1 - x0):
        length = 10 ** math.floor(math.log10(0.5 * (x1 - x0)))
    xa = x1 - 0.05 * (x1 - x0) - length
    ya = y0 + 0.06 * (y1 - y0)
    ax.plot([xa, xa + length], [ya, ya], color=colour, lw=3)
    ax.text(xa + length / 2, ya + 0.02 * (y1 - y0), "%g µm" % length,
            color=colour, ha="center", va="bottom", fontsize=8)


def side_image(scene, index, attenuation):
    """The side view's intensity (rows z from the bottom) and extent."""
    t = scene.entries[index][0]
    gap = scene.gap_at(t)
    ext = scene.extent(gap)
    px = scene.pixel
    xs = np.arange(ext[0] + 0.5 * px, ext[1], px)
    zs = np.arange(ext[2] + 0.5 * px, ext[3], px)
    phi = scene.field(index)
    T = projected_thickness(scene, phi, xs, zs)
    image = 0.92 * np.exp(-T / attenuation)
    plates = np.abs(zs) > gap / 2
    image[plates, :] = 0.25  # the glass plates edge-on
    return image, (xs[0] - px / 2, xs[-1] + px / 2,
                   zs[0] - px / 2, zs[-1] + px / 2)


def bottom_image(scene, index):
    """The bottom view's RGB image and extent."""
    w = scene.plate_half_width(scene.entries[index][0])
    px = max(scene.pixel, w / 400.0)
    xs = np.arange(-w + 0.5 * px, w, px)
    bottom, top, outline = plate_view(scene, scene.field(index), index, xs)
    rgb = np.zeros(bottom.shape + (3,))
    grey = 0.25 * outline
    rgb[..., 0] = np.maximum(grey, top)
    rgb[..., 1] = grey + 0.25 * np.minimum(top, bottom)
    rgb[..., 2] = np.maximum(grey, bottom)
    return np.clip(rgb, 0, 1), (xs[0] - px / 2, xs[-1] + px / 2,
                                xs[0] - px / 2, xs[-1] + px / 2)


def save_figure(fig, path):
    fig.savefig(path, dpi=150)
    plt.close(fig)


def draw_side(scene, index, attenuation, path):
    image, ext = side_image(scene, index, attenuation)
    t = scene.entries[index][0]
    fig, ax = plt.subplots(figsize=(6.4, 6.4 * (ext[3] - ext[2]) /
                                    (ext[1] - ext[0]) + 0.8))
    ax.imshow(image, cmap="gray", vmin=0, vmax=1, origin="lower",
              extent=ext, interpolation="nearest")
    scale_bar(ax, ext)
    ax.set_title("side view, t = %.3g h" % t)
    ax.set_axis_off()
    fig.tight_layout()
    save_figure(fig, path)
    # the image array itself (what the figure shows, one value per pixel)
    np.save(path[:-4] + ".npy", image)
    return {"file": os.path.basename(path), "t_h": t, "extent_um": ext,
            "pixel_um": scene.pixel, "array": os.path.basename(path[:-4])
            + ".npy", "shape": list(image.shape)}


def draw_bottom(scene, index, path):
    rgb, ext = bottom_image(scene, index)
    t = scene.entries[index][0]
    pixel = (ext[1] - ext[0]) / rgb.shape[1]
    fig, ax = plt.subplots(figsize=(6.4, 6.8))
    ax.imshow(rgb, origin="lower", extent=ext, interpolation="nearest")
    scale_bar(ax, ext)
    ax.set_title("bottom view, t = %.3g h (blue: bottom plate, red: top)" % t,
                 fontsize=9)
    ax.set_axis_off()
    fig.tight_layout()
    save_figure(fig, path)
    np.save(path[:-4] + ".npy", rgb)
    return {"file": os.path.basename(path), "t_h": t, "extent_um": ext,
            "pixel_um": pixel, "array": os.path.basename(path[:-4])
            + ".npy", "shape": list(rgb.shape)}


def draw_kymograph(scene, attenuation, path):
    times = [e[0] for e in scene.entries]
    px = scene.pixel
    w = scene.half_width
    xs = np.arange(-w + 0.5 * px, w, px)
    wp = scene.plate_half_width()
    pp = max(px, wp / 400.0)
    xp = np.arange(-wp + 0.5 * pp, wp, pp)
    equator, plate = [], []
    for index in range(len(times)):
        phi = scene.field(index)
        equator.append(0.92 * np.exp(-projected_thickness(
            scene, phi, xs, np.array([0.0]))[0] / attenuation))
        plate.append(plate_line(scene, phi, index, xp))
    edges = np.concatenate([[times[0]], 0.5 * (np.array(times[1:]) +
                                                np.array(times[:-1])),
                            [times[-1]]]) if len(times) > 1 else \
        np.array([times[0] - 0.5, times[0] + 0.5])
    fig, axes = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    s = scene.series
    from matplotlib.colors import LinearSegmentedColormap
    blue = LinearSegmentedColormap.from_list("film", ["black", "blue"])
    for ax, rows, x, p, cmap, title in (
            (axes[0], equator, xs, px, "gray", "equator z = 0 (side view)"),
            (axes[1], plate, xp, pp, blue, "bottom plate (bottom view)")):
        ax.pcolormesh(edges, np.append(x - p / 2, x[-1] + p / 2),
                      np.array(rows).T, cmap=cmap, vmin=0, vmax=1,
                      shading="flat")
        ax.set_ylabel("x [µm]")
        ax.set_title(title, fontsize=9)
    if "R1_um" in s:
        for sign in (1, -1):
            axes[0].plot(s["t_h"], sign * s["R1_um"], "r--", lw=0.8,
                         label="R1 (timeseries.csv)" if sign > 0 else None)
        axes[0].legend(loc="upper right", fontsize=7)
    for column, label in (("R_film_bottom_um", "R_film"),
                          ("r_contact_bottom_um", "contact radius")):
        if column in s and np.any(np.isfinite(s[column])):
            for sign in (1, -1):
                axes[1].plot(s["t_h"], sign * s[column],
                             "--" if label == "R_film" else ":",
                             color="orange" if label == "R_film" else "red",
                             lw=0.8, label=label if sign > 0 else None)
    if axes[1].get_legend_handles_labels()[0]:
        axes[1].legend(loc="upper right", fontsize=7)
    axes[1].set_xlabel("t [h]")
    fig.suptitle("kymograph", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)
    return {"file": os.path.basename(path), "t_h": [times[0], times[-1]]}


def draw_movie(scene, attenuation, out_dir):
    frames = os.path.join(out_dir, "frames")
    os.makedirs(frames, exist_ok=True)
    for index, (t, _) in enumerate(scene.entries):
        side, ext_s = side_image(scene, index, attenuation)
        rgb, ext_b = bottom_image(scene, index)
        fig, axes = plt.subplots(1, 2, figsize=(10, 5))
        axes[0].imshow(side, cmap="gray", vmin=0, vmax=1, origin="lower",
                       extent=ext_s, interpolation="nearest")
        axes[1].imshow(rgb, origin="lower", extent=ext_b,
                       interpolation="nearest")
        for ax, ext, title in ((axes[0], ext_s, "side"),
                               (axes[1], ext_b, "bottom")):
            scale_bar(ax, ext)
            ax.set_title(title, fontsize=9)
            ax.set_axis_off()
        fig.suptitle("t = %.3g h" % t)
        fig.tight_layout()
        # even pixel counts for the H.264 encoder
        fig.savefig(os.path.join(frames, "frame_%05d.png" % index), dpi=100)
        plt.close(fig)
    ffmpeg = shutil.which("ffmpeg")
    movie = os.path.join(out_dir, "movie.mp4")
    if ffmpeg is None:
        print("pictures: ffmpeg not found (scripts/install-deps installs "
              "it); the frames are in %s" % frames, file=sys.stderr)
        return {"frames": len(scene.entries), "movie": None}
    result = subprocess.run(
        [ffmpeg, "-y", "-loglevel", "error", "-framerate", "8", "-i",
         os.path.join(frames, "frame_%05d.png"), "-vf",
         "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", movie],
        capture_output=True, text=True)
    if result.returncode != 0:
        raise PictureError("ffmpeg failed: %s" % result.stderr.strip())
    return {"frames": len(scene.entries), "movie": "movie.mp4"}


def main(argv=None):
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir")
    parser.add_argument("--views", default="side,bottom,kymograph",
                        help="comma-separated, of %s (default: "
                        "side,bottom,kymograph)" % ", ".join(VIEWS))
    parser.add_argument("--time", type=float, default=None,
                        help="time of the side and bottom views [h] "
                        "(default: the last output)")
    parser.add_argument("--out", default=None,
                        help="folder of the pictures (default: "
                        "RUN_DIR/pictures)")
    parser.add_argument("--attenuation", type=float, default=None,
                        help="attenuation length L of the side view [µm], "
                        "> 0 (default: the aggregate radius R0)")
    parser.add_argument("--pixel", type=float, default=None,
                        help="pixel size [µm], > 0 (default: the domain's "
                        "half-width / 300 in 2D, / 80 in 3D)")
    parser.add_argument("--depth", type=float, default=None,
                        help="planar 2D runs: depth of the slab [µm]")
    args = parser.parse_args(argv)
    views = [v.strip() for v in args.views.split(",") if v.strip()]
    bad = [v for v in views if v not in VIEWS]
    if bad or not views:
        print("pictures: --views: unknown view '%s' (allowed: %s)"
              % (",".join(bad), ", ".join(VIEWS)), file=sys.stderr)
        return 2
    for name, value in (("--attenuation", args.attenuation),
                        ("--pixel", args.pixel), ("--depth", args.depth)):
        if value is not None and not (value > 0 and math.isfinite(value)):
            print("pictures: %s = %s: must be a number > 0" % (name, value),
                  file=sys.stderr)
            return 2
    try:
        scene = Scene(args.run_dir, args.pixel, args.depth)
        out = args.out or os.path.join(args.run_dir, "pictures")
        os.makedirs(out, exist_ok=True)
        if args.attenuation is None:
            args.attenuation = scene.R0
        index = scene.nearest(args.time)
        tag = "t%07.2f" % scene.entries[index][0]
        made = {}
        if "side" in views:
            made["side"] = draw_side(scene, index, args.attenuation,
                                     os.path.join(out, "side_%s.png" % tag))
        if "bottom" in views:
            made["bottom"] = draw_bottom(
                scene, index, os.path.join(out, "bottom_%s.png" % tag))
        if "kymograph" in views:
            made["kymograph"] = draw_kymograph(
                scene, args.attenuation, os.path.join(out, "kymograph.png"))
        if "movie" in views:
            made["movie"] = draw_movie(scene, args.attenuation, out)
    except (PictureError, lio.RunFileError) as e:
        print("pictures: %s" % e, file=sys.stderr)
        return 2
    with open(os.path.join(out, "pictures.json"), "w") as f:
        json.dump(made, f, indent=1)
    for view, entry in made.items():
        print("%-9s %s" % (view, os.path.join(
            out, entry.get("file") or entry.get("movie") or "frames")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
