"""VTK's CPU raycaster (vtkFixedPointVolumeRayCastMapper) with shading on, for a side-by-side
with `tauview bench --shade` / `tauview render --shade` (docs/lighting.md): the same volume,
transfer function (tauview's JSON), sample distance, image size, lighting coefficients and
headlight, and the same camera orbit as tauview's bench (view i at azimuth 360 i / N, the given
elevation; fov 30 with the bounding sphere filling the view, as tauview's orbit camera).

Run with ParaView's Python (its VTK), under a display or Xvfb:
  xvfb-run -a pvpython scripts/vtk_shaded.py --raw ../shared/data/neghip_64x64x64_uint8.raw \
      --dims 64,64,64 --tf ../shared/tf/table1.json --size 256 --step 0.9 --out vtk.png
Prints one line: the median ms per frame over the orbit (after one warm-up frame, which builds
VTK's encoded normals) and where view 0 was saved.
"""
import argparse
import gzip
import json
import math
import os
import statistics
import sys
import tempfile
import time

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (the render window)
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkImageReader, vtkPNGWriter
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow, vtkVolume,
                                         vtkVolumeProperty, vtkWindowToImageFilter)
from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--raw", required=True, help=".raw or .raw.gz, x fastest, little-endian")
    p.add_argument("--dims", required=True, help="X,Y,Z")
    p.add_argument("--type", default="uint8", choices=["uint8", "uint16"])
    p.add_argument("--spacing", default="1,1,1")
    p.add_argument("--tf", required=True, help="tauview TF JSON")
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--step", type=float, default=0.9, help="sample distance in world units")
    p.add_argument("--views", type=int, default=16)
    p.add_argument("--elevation", type=float, default=20)
    p.add_argument("--azimuth", type=float, default=0, help="view 0's azimuth")
    p.add_argument("--ambient", type=float, default=0.1)
    p.add_argument("--diffuse", type=float, default=0.7)
    p.add_argument("--specular", type=float, default=0.2)
    p.add_argument("--specular-power", type=float, default=10)
    p.add_argument("--no-shade", action="store_true")
    p.add_argument("--threads", type=int, default=0, help="0: VTK's default (all cores)")
    p.add_argument("--out", help="PNG of view 0")
    a = p.parse_args()

    nx, ny, nz = (int(v) for v in a.dims.split(","))
    sx, sy, sz = (float(v) for v in a.spacing.split(","))
    path, tmp = a.raw, None
    if path.endswith(".gz"):
        tmp = tempfile.NamedTemporaryFile(suffix=".raw", delete=False)
        with gzip.open(path, "rb") as f:
            tmp.write(f.read())
        tmp.close()
        path = tmp.name
    reader = vtkImageReader()
    reader.SetFileName(path)
    reader.SetFileDimensionality(3)
    reader.SetFileLowerLeft(1)  # x fastest, then y upwards: no flip (as ParaView reads raw files)
    reader.SetDataExtent(0, nx - 1, 0, ny - 1, 0, nz - 1)
    reader.SetDataSpacing(sx, sy, sz)
    # tauview centres the box on the origin (volume.h).
    reader.SetDataOrigin(-(nx - 1) * sx / 2, -(ny - 1) * sy / 2, -(nz - 1) * sz / 2)
    reader.SetDataByteOrderToLittleEndian()
    if a.type == "uint8":
        reader.SetDataScalarTypeToUnsignedChar()
    else:
        reader.SetDataScalarTypeToUnsignedShort()
    reader.Update()

    with open(a.tf) as f:
        tf = json.load(f)
    opacity = vtkPiecewiseFunction()
    for s, al in tf["opacity"]:
        opacity.AddPoint(s, al)
    color = vtkColorTransferFunction()
    for s, r, g, b in tf["color"]:
        color.AddRGBPoint(s, r, g, b)
    prop = vtkVolumeProperty()
    prop.SetScalarOpacity(opacity)
    prop.SetColor(color)
    prop.SetScalarOpacityUnitDistance(tf.get("unit_distance", 1.0))
    prop.SetInterpolationTypeToLinear()
    if not a.no_shade:
        prop.ShadeOn()
    prop.SetAmbient(a.ambient)
    prop.SetDiffuse(a.diffuse)
    prop.SetSpecular(a.specular)
    prop.SetSpecularPower(a.specular_power)

    mapper = vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputConnection(reader.GetOutputPort())
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetSampleDistance(a.step)
    mapper.SetImageSampleDistance(1.0)
    if a.threads > 0:
        mapper.SetNumberOfThreads(a.threads)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    ren = vtkRenderer()
    ren.AddVolume(volume)
    ren.SetBackground(0, 0, 0)
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.AddRenderer(ren)
    win.SetSize(a.size, a.size)
    cam = ren.GetActiveCamera()
    radius = 0.5 * math.sqrt(((nx - 1) * sx) ** 2 + ((ny - 1) * sy) ** 2 + ((nz - 1) * sz) ** 2)
    dist = radius / math.sin(math.radians(15))
    cam.SetViewAngle(30)
    cam.SetFocalPoint(0, 0, 0)

    def view(i):
        # tauview's orbit_camera: backward = (sin az cos el, sin el, cos az cos el), up = backward x right.
        az = math.radians(a.azimuth + 360.0 * i / a.views)
        el = math.radians(a.elevation)
        back = (math.sin(az) * math.cos(el), math.sin(el), math.cos(az) * math.cos(el))
        right = (math.cos(az), 0.0, -math.sin(az))
        up = (back[1] * right[2] - back[2] * right[1], back[2] * right[0] - back[0] * right[2],
              back[0] * right[1] - back[1] * right[0])
        cam.SetPosition(dist * back[0], dist * back[1], dist * back[2])
        cam.SetViewUp(*up)
        ren.ResetCameraClippingRange()

    view(0)
    win.Render()  # warm-up: encoded normals, shading tables
    times = []
    for i in range(a.views):
        view(i)
        t = time.perf_counter()
        win.Render()
        times.append((time.perf_counter() - t) * 1000.0)
    view(0)
    win.Render()
    if a.out:
        grab = vtkWindowToImageFilter()
        grab.SetInput(win)
        grab.ReadFrontBufferOff()
        grab.Update()
        w = vtkPNGWriter()
        w.SetFileName(a.out)
        w.SetInputConnection(grab.GetOutputPort())
        w.Write()
    ms = statistics.median(times)
    print("vtk_shaded: %s, %s, %dx%d, d=%g, shade %s: median %.1f ms per frame (%.1f fps) over %d views%s" %
          (os.path.basename(a.raw), os.path.basename(a.tf), a.size, a.size, a.step, "off" if a.no_shade else "on",
           ms, 1000.0 / ms, a.views, (", view 0 in " + a.out) if a.out else ""))
    sys.stdout.flush()
    if tmp:
        os.unlink(tmp.name)


if __name__ == "__main__":
    main()
