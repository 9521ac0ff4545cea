"""Run by the ParaView GUI (paraview --script): loads the plugin, shows neghip as tauview Volume
and writes what the GUI's representation menu offers to $TAUVIEW_GUI_OUT."""
import os
from paraview.simple import *  # noqa: F401,F403

LoadPlugin(os.environ["TAUVIEW_PLUGIN"], ns=globals())
raw = os.environ.get("TAUVIEW_RAW")
if raw:
    src = ImageReader(FileNames=[raw], DataScalarType="unsigned char", DataExtent=[0, 63, 0, 63, 0, 63],
                      FileDimensionality=3)
    array = "ImageFile"
else:
    src = Wavelet()
    array = "RTData"
rep = Show(src)
rep.Representation = "tauview Volume"
ColorBy(rep, ("POINTS", array))
GetOpacityTransferFunction(array).Points = [0, 0, 0.5, 0, 40, 0, 0.5, 0, 120, 0.3, 0.5, 0, 255, 0.6, 0.5, 0]
view = GetActiveView()
view.CameraPosition = [150, 120, 200]
view.CameraFocalPoint = [31.5, 31.5, 31.5]
view.CameraViewUp = [0, 1, 0]
Render()
with open(os.environ["TAUVIEW_GUI_OUT"], "w") as f:
    f.write("representation=%s\n" % rep.Representation)
    f.write("available=%s\n" % ",".join(rep.Representation.Available))
