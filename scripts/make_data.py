"""Regenerates the small scenes in data/ (pvpython, PYTHONPATH=build/python).

    pvpython scripts/make_data.py [OUTDIR]

data/cornell_box_r4.vtp: the CornellBox source at Resolution 4 (304 patches,
Reflectance, Emission, SurfaceId), a ready input for ./run.sh and ParaView.
"""
import os
import sys

from hemirad import vtkCornellBoxSource
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter


def cornell_r4():
    src = vtkCornellBoxSource()
    src.SetResolution(4)
    src.Update()
    return src.GetOutput()


def main(outdir):
    os.makedirs(outdir, exist_ok=True)
    w = vtkXMLPolyDataWriter()
    w.SetFileName(os.path.join(outdir, "cornell_box_r4.vtp"))
    w.SetInputData(cornell_r4())
    w.SetDataModeToBinary()  # appended data does not parse with Debian 12's expat
    w.Write()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "data"))
