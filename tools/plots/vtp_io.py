"""Readers of a slagdem run's ParaView series (particles.pvd and its *.vtp files) with VTK's own
XML reader, for check_vtk.py."""
import os
import re
import xml.etree.ElementTree as ET

VTP_ARRAYS = {"id": 1, "radius": 1, "material": 1, "velocity": 3, "omega": 3}  # name -> components
VTP_TYPES = {"id": "long long", "radius": "double", "material": "int", "velocity": "double",
             "omega": "double"}  # VTK's GetDataTypeAsString() for Int64/Float64/Int32


def read_pvd(path):
    """The (timestep, absolute .vtp path) entries of a ParaView collection file."""
    root = ET.parse(path).getroot()
    coll = root.find("Collection")
    if root.tag != "VTKFile" or root.get("type") != "Collection" or coll is None:
        raise ValueError(f"{path}: not a VTKFile of type Collection")
    folder = os.path.dirname(os.path.abspath(path))
    out = []
    for ds in coll.findall("DataSet"):
        if ds.get("file") is None:
            raise ValueError(f"{path}: DataSet without a file attribute")
        out.append((float(ds.get("timestep", "nan")), os.path.join(folder, ds.get("file"))))
    return out


def _vtk_messages(text):
    """One line per VTK error: 'vtkClass (0x..): message' -> 'vtkClass: message'."""
    out = []
    for chunk in re.split(r"(?:^|\n)ERROR: In [^\n]*\n", "\n" + text)[1:]:
        line = chunk.strip().splitlines()[0] if chunk.strip() else "unknown error"
        out.append(re.sub(r"^(\w+) \(0x[0-9a-fA-F]+\)", r"\1", line))
    return out


def read_vtp(path):
    """Read a .vtp with vtkXMLPolyDataReader.  Returns (polydata, errors): errors lists the
    error messages VTK reported (the reader's ErrorEvents, plus errors of helper objects such
    as the XML parser caught by a string output window); an empty list means a clean read."""
    import vtk
    if not os.path.isfile(path):
        return None, [f"file not found: {path}"]
    errors = []
    window = vtk.vtkStringOutputWindow()
    previous = vtk.vtkOutputWindow.GetInstance()
    vtk.vtkOutputWindow.SetInstance(window)
    vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)  # no duplicate on stderr
    try:
        reader = vtk.vtkXMLPolyDataReader()

        @vtk.calldata_type(vtk.VTK_STRING)
        def on_error(_obj, _event, message):
            errors.extend(_vtk_messages(str(message)) or [str(message).strip()])

        reader.AddObserver(vtk.vtkCommand.ErrorEvent, on_error)
        reader.SetFileName(path)
        reader.Update()
        errors += _vtk_messages(window.GetOutput())
        if reader.GetErrorCode() and not errors:
            errors.append(f"reader error code {reader.GetErrorCode()}")
        return reader.GetOutput(), errors
    finally:
        vtk.vtkOutputWindow.SetInstance(previous)
