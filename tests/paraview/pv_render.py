"""Renders a volume with the tauview Volume representation in pvbatch (any number of MPI ranks)
and checks the images: against `tauview render` of the same camera and TF, and against images
of another run (one rank). Exit status 1 when a check fails.

pvbatch pv_render.py --plugin TauviewVolume.so --raw FILE --dims X,Y,Z --tf TF.json
        --out PREFIX [--methods preint,standard] [--shaded preint-full standard/fixed:40,30]
        [--tauview BIN] [--compare PREFIX]

--shaded renders these methods again with the volume property's shading on (VTK's defaults:
ambient 0.1, diffuse 0.7, specular 0.2, power 10), each with a headlight or, after a slash, a
light as `tauview render --light` takes it (the representation's TauviewLight properties), and
after another slash `go:LO,HI`, gradient opacity (TauviewGradientOpacity*, `--gradient-opacity`).
"""
import argparse
import json
import math
import subprocess
import sys

from paraview.simple import *  # noqa: F401,F403 (pvbatch's API)
from paraview import servermanager
import vtk

METHODS = ["standard", "preint", "preint-simple", "preint-exact", "preint-full", "reference"]


def parse():
    p = argparse.ArgumentParser()
    p.add_argument("--plugin", required=True)
    p.add_argument("--raw", help="a uint8 raw volume (else --wavelet)")
    p.add_argument("--wavelet", help="ParaView's float32 Wavelet source over X,Y,Z points instead")
    p.add_argument("--dims")
    p.add_argument("--tf", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--methods", default="preint")
    p.add_argument("--shaded", nargs="+", default=[], help="methods rendered again with shading: METHOD[/LIGHT] ...")
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--azimuth", type=float, default=62.0)
    p.add_argument("--elevation", type=float, default=24.0)
    p.add_argument("--step", type=float, default=0.5)
    p.add_argument("--threshold", type=float, default=0.0)
    p.add_argument("--ortho", action="store_true")
    p.add_argument("--no-ess", action="store_true")
    p.add_argument("--min-pixels", type=int, default=100, help="fewest non-black pixels an image must have")
    p.add_argument("--max-pixels", type=int, help="most non-black pixels an image may have")
    p.add_argument("--tauview")
    p.add_argument("--compare")
    p.add_argument("--rmse", type=float, default=1.0, help="max RMSE against tauview render, in 1/255")
    p.add_argument("--mean", type=float, default=0.5, help="max mean difference against --compare, in 1/255")
    p.add_argument("--p99", type=float, default=2.0, help="max 99th percentile against --compare, in 1/255")
    p.add_argument("--shaded-max", type=int, help="max difference of a shaded image against --compare, in 1/255")
    return p.parse_args()


def tauview_tf_samples(tf):
    """The tauview TF at every integer data value: tau and colour linear between points."""
    unit = tf.get("unit_distance", 1.0)
    op = [(s, -math.log(1.0 - a) / unit) for s, a in tf["opacity"]]
    col = tf["color"]

    def lerp(points, s, k):
        if s <= points[0][0]:
            return points[0][k]
        if s >= points[-1][0]:
            return points[-1][k]
        for (s0, *v0), (s1, *v1) in zip(points, points[1:]):
            if s0 <= s <= s1:
                f = (s - s0) / (s1 - s0)
                return v0[k - 1] + f * (v1[k - 1] - v0[k - 1])
        return points[-1][k]

    out = []
    for s in range(256):
        tau = lerp(op, s, 1)
        out.append((s, 1.0 - math.exp(-tau * unit), lerp(col, s, 1), lerp(col, s, 2), lerp(col, s, 3)))
    return unit, out


def read_png(path):
    r = vtk.vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    dims = img.GetDimensions()
    arr = img.GetPointData().GetScalars()
    comps = arr.GetNumberOfComponents()
    data = bytes(memoryview(arr))
    rgb = bytearray()
    for i in range(dims[0] * dims[1]):
        rgb += data[i * comps:i * comps + 3]
    return dims[0], dims[1], bytes(rgb)


def diff_stats(a, b):
    """RMSE, mean and 99th percentile of the absolute per-channel difference, in 1/255."""
    if a[0] != b[0] or a[1] != b[1]:
        return None
    d = [abs(x - y) for x, y in zip(a[2], b[2])]
    n = len(d)
    hist = [0] * 256
    for x in d:
        hist[x] += 1
    acc, p99 = 0, 0
    for v in range(256):
        acc += hist[v]
        if acc >= 0.99 * n:
            p99 = v
            break
    return (math.sqrt(sum(x * x for x in d) / n), sum(d) / n, p99, max(d))


def main():
    args = parse()
    LoadPlugin(args.plugin, ns=globals())
    if args.raw:
        nx, ny, nz = (int(v) for v in args.dims.split(","))
        reader = ImageReader(FileNames=[args.raw])
        reader.DataScalarType = "unsigned char"
        reader.DataByteOrder = "LittleEndian"
        reader.DataExtent = [0, nx - 1, 0, ny - 1, 0, nz - 1]
        reader.FileDimensionality = 3
        array = "ImageFile"
    else:
        nx, ny, nz = (int(v) for v in args.wavelet.split(","))
        reader = Wavelet(WholeExtent=[0, nx - 1, 0, ny - 1, 0, nz - 1])
        array = "RTData"

    view = CreateView("RenderView")
    view.ViewSize = [args.size, args.size]
    view.OrientationAxesVisibility = 0
    view.UseFXAA = 0  # ParaView's default anti-aliasing pass blurs every edge of the image
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [0, 0, 0]
    rep = Show(reader, view)
    rep.Representation = "tauview Volume"
    ColorBy(rep, ("POINTS", array))
    with open(args.tf) as f:
        tf = json.load(f)
    unit, samples = tauview_tf_samples(tf)
    lut = GetColorTransferFunction(array)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.ColorSpace = "RGB"
    lut.Discretize = 0  # else GetColor answers from an 8-bit table
    lut.RGBPoints = [v for s, a, r, g, b in samples for v in (s, r, g, b)]
    pwf = GetOpacityTransferFunction(array)
    pwf.Points = [v for s, a, r, g, b in samples for v in (s, a, 0.5, 0.0)]
    rep.LookupTable = lut
    rep.ScalarOpacityFunction = pwf
    rep.ScalarOpacityUnitDistance = unit
    rep.TauviewSampleDistance = args.step
    rep.TauviewThreshold = args.threshold

    # tauview's orbit camera: the box centre, fov 30, the bounding sphere tangent to the frustum.
    c = [(nx - 1) / 2.0, (ny - 1) / 2.0, (nz - 1) / 2.0]
    radius = 0.5 * math.sqrt((nx - 1) ** 2 + (ny - 1) ** 2 + (nz - 1) ** 2)
    az, el = math.radians(args.azimuth), math.radians(args.elevation)
    back = [math.sin(az) * math.cos(el), math.sin(el), math.cos(az) * math.cos(el)]
    right = [math.cos(az), 0.0, -math.sin(az)]
    up = [back[1] * right[2] - back[2] * right[1], back[2] * right[0] - back[0] * right[2],
          back[0] * right[1] - back[1] * right[0]]
    dist = radius / math.sin(math.radians(15))
    view.CameraFocalPoint = c
    view.CameraPosition = [c[i] + back[i] * dist for i in range(3)]
    view.CameraViewUp = up
    view.CameraViewAngle = 30
    view.CameraParallelProjection = 1 if args.ortho else 0
    view.CameraParallelScale = radius
    rep.TauviewEmptySpaceSkipping = 0 if args.no_ess else 1

    failed = []
    unshaded, shaded = {}, {}
    ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
    runs = [(m, None) for m in args.methods.split(",") if m]
    for e in args.shaded:
        parts = e.split("/")
        go = [p[len("go:"):] for p in parts[1:] if p.startswith("go:")]
        lights = [p for p in parts[1:] if not p.startswith("go:")]
        runs.append((parts[0], lights[0] if lights else "head", go[0] if go else None))
    runs = [r if len(r) == 3 else r + (None,) for r in runs]
    for method, light, go in runs:
        rep.TauviewMethod = method
        name = method
        shade_args = []
        rep.Shade = 0 if light is None else 1
        if light is not None:
            rep.Ambient, rep.Diffuse, rep.Specular, rep.SpecularPower = 0.1, 0.7, 0.2, 10.0
            if light == "head":
                rep.TauviewLight = "headlight"
            else:
                az, el = (float(v) for v in light[len("fixed:"):].split(","))
                rep.TauviewLight = "fixed"
                rep.TauviewLightAzimuth, rep.TauviewLightElevation = az, el
            name = "%s_shade_%s" % (method, light.replace(":", "").replace(",", "_"))
            shade_args = ["--shade", "--ambient", "0.1", "--diffuse", "0.7", "--specular", "0.2",
                          "--specular-power", "10", "--light", light]
            rep.TauviewGradientOpacity = 0 if go is None else 1
            if go is not None:
                rep.TauviewGradientOpacityRange = [float(v) for v in go.split(",")]
                name += "_go" + go.replace(",", "_")
                shade_args += ["--gradient-opacity", go]
        Render(view)
        out = "%s_%s.png" % (args.out, name)
        SaveScreenshot(out, view, ImageResolution=[args.size, args.size], TransparentBackground=0)
        img = read_png(out)
        alpha_pixels = sum(1 for i in range(0, len(img[2]), 3) if img[2][i:i + 3] != b"\0\0\0")
        print("ranks %d method %s: %d non-black pixels" % (ranks, name, alpha_pixels))
        if alpha_pixels < args.min_pixels:
            failed.append("%s: the image is (nearly) empty" % name)
        if args.max_pixels is not None and alpha_pixels > args.max_pixels:
            failed.append("%s: %d non-black pixels (at most %d expected)" % (name, alpha_pixels, args.max_pixels))
        if light is None:
            unshaded[method] = img
        elif go is None:
            shaded[(method, light)] = img
        if go is not None and (method, light) in shaded:
            # Gradient opacity must have reached the image.
            st = diff_stats(img, shaded[(method, light)])
            print("  against shaded without gradient opacity: mean %.3f/255" % st[1])
            if st[1] < 1.0:
                failed.append("%s: mean %.3f/255 against no gradient opacity (not applied?)" % (name, st[1]))
        elif light is not None and go is None and method in unshaded:
            # Shading must have reached the image: it differs from the unshaded one.
            st = diff_stats(img, unshaded[method])
            print("  against unshaded: mean %.3f/255" % st[1])
            if st[1] < 1.0:
                failed.append("%s: mean %.3f/255 against unshaded (shading not applied?)" % (name, st[1]))
        if args.tauview:
            ref = "%s_%s_tauview.png" % (args.out, name)
            subprocess.run([args.tauview, "render", args.raw, "--dims", args.dims, "--type", "uint8",
                            "--tf", args.tf, "--method", method, "--step", str(args.step),
                            "--threshold", str(args.threshold), "--size", str(args.size),
                            "--azimuth", str(args.azimuth), "--elevation", str(args.elevation),
                            "--background", "0,0,0", "-o", ref] + (["--ortho"] if args.ortho else []) +
                           (["--no-ess"] if args.no_ess else []) + shade_args, check=True)
            st = diff_stats(img, read_png(ref))
            print("  against tauview render: RMSE %.3f/255, mean %.3f/255, p99 %d/255, max %d/255" % st)
            if st[0] > args.rmse:
                failed.append("%s: RMSE %.3f/255 against tauview render (limit %.3f)" % (name, st[0], args.rmse))
        if args.compare:
            st = diff_stats(img, read_png("%s_%s.png" % (args.compare, name)))
            print("  against %s: RMSE %.3f/255, mean %.3f/255, p99 %d/255, max %d/255" % ((args.compare,) + st))
            if st[1] > args.mean or st[2] > args.p99:
                failed.append("%s: mean %.3f/255, p99 %d/255 against the other run" % (name, st[1], st[2]))
            # The largest difference is where a piece's gradients would differ from the whole
            # volume's: at its boundary, if the neighbour's voxels were missing (one ghost plane
            # too few gave 5/255 on neghip, two ranks; the 8-bit compositing alone gives 2/255).
            if light is not None and args.shaded_max is not None and st[3] > args.shaded_max:
                failed.append("%s: max %d/255 against the other run (limit %d)" % (name, st[3], args.shaded_max))
    for f in failed:
        print("FAILED " + f)
    print("%d passed, %d failed" % (len(runs) - len(set(f.split(":")[0] for f in failed)),
                                    len(set(f.split(":")[0] for f in failed))))
    sys.stdout.flush()
    if failed:
        sys.exit(1)


main()
