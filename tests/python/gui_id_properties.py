"""The Python half of test gui.id_properties (gui_id_properties.xml): run in
the GUI's Python Shell by the playback, it reads what the Hemisphere Radiosity
filter itself (the VTK object behind the proxy, its PrintSelf and outputs)
took from the properties panel's id widgets, and prints the HEMIRAD-GUI-IDS
line that the test matches. Each check_* call adds name=ok or name=FAILED."""
import sys

from paraview.simple import FindSource

gui_ids_results = []


def gui_ids_check(name, ok):
    gui_ids_results.append("%s=%s" % (name, "ok" if ok else "FAILED"))


def gui_ids_filter():
    return FindSource("HemisphereRadiosity1").GetClientSideObject()


def gui_ids_printed(name):
    """The value the VTK filter prints for a property (PrintSelf: "Rays: 20000")."""
    for line in str(gui_ids_filter()).splitlines():
        key, _, value = line.strip().partition(": ")
        if key == name:
            return value.split()[0]
    return None


def gui_ids_field(name):
    array = gui_ids_filter().GetOutputDataObject(0).GetFieldData().GetAbstractArray(name)
    return array.GetVariantValue(0).ToTypeInt64() if array else None


def gui_ids_values(port, name):
    """The distinct values of a cell array (port 1) or column (port 2)."""
    data = gui_ids_filter().GetOutputDataObject(port)
    array = data.GetColumnByName(name) if port == 2 else data.GetCellData().GetArray(name)
    if array is None:
        return None
    return sorted({int(array.GetTuple1(k)) for k in range(array.GetNumberOfTuples())})


def check_applied():
    """After the first Apply: every id property as typed, in the filter and its outputs."""
    rad = FindSource("HemisphereRadiosity1")
    gui_ids_check("rays", rad.Rays == 20000 and gui_ids_printed("Rays") == "20000"
                  and gui_ids_field("TracedRays") == 20000)
    top = 2**63 - 1
    gui_ids_check("seed", rad.Seed == top and gui_ids_printed("Seed") == str(top)
                  and gui_ids_field("Seed") == top)
    gui_ids_check("memory-limit", gui_ids_printed("MemoryLimit") == "100000")
    gui_ids_check("glyph-ids", list(rad.GlyphPatchIds) == [3, 7, 11]
                  and gui_ids_values(1, "PatchId") == [3, 7, 11])
    gui_ids_check("view-factor-rays", gui_ids_printed("ViewFactorRaysPerPatch") == "1000"
                  and gui_ids_field("ViewFactorRays") == 2000)
    gui_ids_check("view-factor-ids", list(rad.ViewFactorPatchIds) == [0, 5]
                  and gui_ids_values(2, "i") == [0, 5])


def check_cleared_glyphs():
    """After GlyphPatchIds was emptied: no ids, so the GlyphCount (4) most
    subdivided patches are drawn."""
    rad = FindSource("HemisphereRadiosity1")
    drawn = gui_ids_values(1, "PatchId") or []
    gui_ids_check("glyph-ids-cleared", len(rad.GlyphPatchIds) == 0
                  and gui_ids_printed("GlyphPatchIds") == "0" and 0 < len(drawn) <= 4
                  and drawn != [3, 7, 11])


def check_rays_as_typed():
    """After Rays 0 (out of range): kept as typed on the proxy, clamped to 1
    by the filter (which said so in a warning)."""
    rad = FindSource("HemisphereRadiosity1")
    gui_ids_check("rays-as-typed", rad.Rays == 0 and gui_ids_printed("Rays") == "1"
                  and gui_ids_field("TracedRays") == 1)


def report():
    sys.__stdout__.write("HEMIRAD-GUI-IDS %s\n" % " ".join(gui_ids_results))
    sys.__stdout__.flush()
