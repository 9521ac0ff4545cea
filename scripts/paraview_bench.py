"""pvbatch benchmark (scripts/paraview_bench.sh): frames per second of the tauview Volume
representation against ParaView's default volume representation with its CPU ray-cast mapper,
in the same run, on the same data, camera orbit and transfer function."""
import argparse
import json
import math
import statistics
import sys
import time

from paraview.simple import *  # noqa: F401,F403


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--plugin", required=True)
    p.add_argument("--raw", required=True)
    p.add_argument("--dims", default="256,256,256")
    p.add_argument("--tf", required=True)
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--frames", type=int, default=8)
    p.add_argument("--step", type=float, default=1.0)
    p.add_argument("--threads", type=int, default=0, help="tauview threads per rank (0: all cores)")
    p.add_argument("--shade", action="store_true",
                   help="the volume property's Shade on (VTK's 0.1, 0.7, 0.2, 10, headlight) for both mappers")
    args = p.parse_args()
    LoadPlugin(args.plugin, ns=globals())
    nx, ny, nz = (int(v) for v in args.dims.split(","))
    reader = ImageReader(FileNames=[args.raw])
    reader.DataScalarType = "unsigned char"
    reader.DataExtent = [0, nx - 1, 0, ny - 1, 0, nz - 1]
    reader.FileDimensionality = 3
    view = CreateView("RenderView")
    view.ViewSize = [args.size, args.size]
    view.OrientationAxesVisibility = 0
    view.UseFXAA = 0
    rep = Show(reader, view)
    ColorBy(rep, ("POINTS", "ImageFile"))
    with open(args.tf) as f:
        tf = json.load(f)
    unit = tf.get("unit_distance", 1.0)
    lut = GetColorTransferFunction("ImageFile")
    lut.AutomaticRescaleRangeMode = "Never"
    lut.ColorSpace = "RGB"
    lut.Discretize = 0
    lut.RGBPoints = [v for s, r, g, b in tf["color"] for v in (s, r, g, b)]
    pwf = GetOpacityTransferFunction("ImageFile")
    pwf.Points = [v for s, a in tf["opacity"] for v in (s, a, 0.5, 0.0)]
    rep.ScalarOpacityUnitDistance = unit
    if args.shade:
        # On the shared volume property: ParaView's CPU mapper and tauview's read the same values.
        rep.Shade = 1
        rep.Ambient, rep.Diffuse, rep.Specular, rep.SpecularPower = 0.1, 0.7, 0.2, 10.0
    shaded = " shaded" if args.shade else ""
    c = [(nx - 1) / 2.0, (ny - 1) / 2.0, (nz - 1) / 2.0]
    radius = 0.5 * math.sqrt((nx - 1) ** 2 + (ny - 1) ** 2 + (nz - 1) ** 2)
    dist = radius / math.sin(math.radians(15))
    view.CameraFocalPoint = c
    view.CameraViewAngle = 30

    def orbit(i):
        az = math.radians(360.0 * i / args.frames)
        view.CameraPosition = [c[0] + dist * math.sin(az), c[1], c[2] + dist * math.cos(az)]
        view.CameraViewUp = [0, 1, 0]

    def run(name):
        orbit(0)
        Render(view)  # warm-up: tables, layouts, textures
        times = []
        for i in range(args.frames):
            orbit(i)
            t = time.perf_counter()
            Render(view)
            times.append((time.perf_counter() - t) * 1000.0)
        ms = statistics.median(times)
        print("BENCH %s: median %.1f ms per frame, %.2f fps (%d frames, %dx%d)" %
              (name, ms, 1000.0 / ms, args.frames, args.size, args.size))
        sys.stdout.flush()
        return ms

    rep.Representation = "tauview Volume"
    rep.TauviewMethod = "preint"
    rep.TauviewSampleDistance = args.step
    rep.TauviewThreads = args.threads
    tau = run("tauview preint d=%g%s" % (args.step, shaded))
    rep.Representation = "Volume"
    rep.VolumeRenderingMode = "Ray Cast Only"  # vtkFixedPointVolumeRayCastMapper, the CPU one
    pv = run("ParaView CPU ray cast (its default d)%s" % shaded)
    print("BENCH speed-up %.1fx" % (pv / tau))


main()
