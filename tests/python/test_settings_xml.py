"""The plugin XML and the filter's properties against the engine's settings
table (hemirad/settings.h, as vtkHemisphereRadiosity.GetSettingsTable()
exports it): for every table setting, plugin/HemiRad.xml has a property of
HemisphereRadiosity whose default, range domain (min and max), enumeration
(value = index, text = name), boolean domain, advanced visibility, command and
property group are the table's, and the filter's defaults and
Get<name>MinValue / MaxValue are the table's too. Every XML property is a
table setting.

ParaView 5.11 reads IntRangeDomain bounds as int: an IdType property's
maximum beyond 2^31 (Rays 2^62, Seed and MemoryLimit 2^63-1) is in the XML
for the reader and this test, ParaView itself leaves it open and the filter
clamps. Its properties panel draws no widget for an IdTypeVectorProperty, so
every one names the plugin's (panel_widget="hemirad_ids",
plugin/pqHemiRadIdsWidget), which takes its range from the same table.
"""
import json
import os
import xml.etree.ElementTree as ET

from hemirad import vtkHemisphereRadiosity
from testing import check, finish

XML = os.path.join(os.environ["HEMIRAD_SOURCE"], "plugin", "HemiRad.xml")
table = json.loads(vtkHemisphereRadiosity.GetSettingsTable())
settings = table["settings"]

root = ET.parse(XML).getroot()
proxy = root.find("./ProxyGroup[@name='filters']/SourceProxy[@name='HemisphereRadiosity']")
check(proxy is not None, "plugin/HemiRad.xml has the HemisphereRadiosity filter")
properties = {p.get("name"): p for p in proxy if p.tag.endswith("VectorProperty")}
groups = {}
for g in proxy.findall("PropertyGroup"):
    for member in g.findall("Property"):
        groups[member.get("name")] = g.get("label")

# The XML element and domain each kind of setting needs.
ELEMENT = {"integer": ("IntVectorProperty", "IdTypeVectorProperty"),
           "real": ("DoubleVectorProperty",), "boolean": ("IntVectorProperty",),
           "choice": ("IntVectorProperty",), "text": ("StringVectorProperty",),
           "ids": ("IdTypeVectorProperty",)}
RANGE = {"IntVectorProperty": "IntRangeDomain", "IdTypeVectorProperty": "IntRangeDomain",
         "DoubleVectorProperty": "DoubleRangeDomain"}


def number(text, kind):
    return int(text) if kind in ("integer", "choice", "boolean") else float(text)


def check_default(s, p):
    kind, text = s["kind"], p.get("default_values")
    if kind == "ids":
        check(text is None and p.get("number_of_elements") == "0",
              "%s: no default ids (number_of_elements 0)" % s["name"])
    elif kind == "text":
        check(text == s["default"], "%s: default_values %r = table %r" % (s["name"], text, s["default"]))
    else:
        table_default = int(s["default"]) if kind == "boolean" else s["default"]
        check(text is not None and number(text, kind) == table_default,
              "%s: default_values %s = table %s" % (s["name"], text, table_default))


def check_domains(s, p):
    kind, name = s["kind"], s["name"]
    if kind in ("integer", "real"):
        domain = p.find(RANGE[p.tag])
        check(domain is not None, "%s: has a %s" % (name, RANGE[p.tag]))
        if domain is not None:
            for bound, key in (("min", "minimum"), ("max", "maximum")):
                text = domain.get(bound)
                check(text is not None and number(text, kind) == s[key],
                      "%s: range %s %s = table %s" % (name, bound, text, s[key]))
    if kind == "choice":
        entries = [(int(e.get("value")), e.get("text")) for e in p.findall("EnumerationDomain/Entry")]
        check(entries == list(enumerate(s["choices"])),
              "%s: enumeration %s = table's choices by index" % (name, [t for _, t in entries]))
    check((p.find("BooleanDomain") is not None) == (kind == "boolean"),
          "%s: a BooleanDomain iff the table says boolean" % name)


def check_property(s, p):
    name = s["name"]
    check(p.tag in ELEMENT[s["kind"]], "%s: a %s (%s in the table)" % (name, p.tag, s["kind"]))
    command = "Set" + name[:-1] if s["kind"] == "ids" else "Set" + name
    check(p.get("command") == command, "%s: command %s" % (name, p.get("command")))
    check_default(s, p)
    check_domains(s, p)
    check((p.get("panel_visibility") == "advanced") == s["advanced"],
          "%s: panel_visibility advanced iff the table says advanced (%s)" % (name, s["advanced"]))
    check(groups.get(name) == s["group"],
          "%s: in property group %s (table: %s)" % (name, groups.get(name), s["group"]))
    if p.tag == "IdTypeVectorProperty":
        check(p.get("panel_widget") == "hemirad_ids",
              "%s: panel_widget hemirad_ids (ParaView 5.11 draws none for an IdTypeVectorProperty;"
              " it has %r)" % (name, p.get("panel_widget")))


# The filter itself: defaults and ranges from the same table.
def check_filter(s, f):
    name, kind = s["name"], s["kind"]
    if kind == "ids":
        check(f.GetNumberOfGlyphPatchIds() == 0, "filter: no %s by default" % name)
        check(vtkHemisphereRadiosity.GetSettingRangeError(name, 0) == ""
              and vtkHemisphereRadiosity.GetSettingRangeError(name, -1) != "",
              "filter: GetSettingRangeError(%s) takes ids from 0" % name)
        return
    value = getattr(f, "Get" + name)()
    expected = int(s["default"]) if kind == "boolean" else s["default"]
    check(value == expected, "filter: %s defaults to %r (table %r)" % (name, value, expected))
    if kind == "integer":
        # The GUI's id widgets mark values by the same range, exactly.
        error = vtkHemisphereRadiosity.GetSettingRangeError
        lo, hi = s["minimum"], s["maximum"]
        check(error(name, lo) == "" and error(name, hi) == "",
              "filter: GetSettingRangeError(%s) accepts the table's bounds" % name)
        outside = [v for v in (lo - 1, hi + 1) if -2**63 <= v < 2**63]
        check(all(error(name, v).startswith("%s is %d; it must be" % (name, v)) for v in outside),
              "filter: GetSettingRangeError(%s) names %s" % (name, outside))
    if hasattr(f, "Get%sMinValue" % name):
        bounds = (getattr(f, "Get%sMinValue" % name)(), getattr(f, "Get%sMaxValue" % name)())
        check(bounds == (s["minimum"], s["maximum"]),
              "filter: %s range %s = table [%s, %s]" % (name, bounds, s["minimum"], s["maximum"]))
    else:
        check(name == "Strategy" or kind == "text" or kind == "boolean",
              "filter: %s has Get%sMinValue/MaxValue" % (name, name))


f = vtkHemisphereRadiosity()
for s in settings:
    p = properties.get(s["name"])
    check(p is not None, "%s: the XML has a property for the table setting" % s["name"])
    if p is not None:
        check_property(s, p)
    check_filter(s, f)
names = {s["name"] for s in settings}
check(set(properties) <= names,
      "every XML property is a table setting (extra: %s)" % sorted(set(properties) - names))
check(list(properties) == [s["name"] for s in settings],
      "the XML lists the properties in the table's order")
finish()
