"""Every option of a solve, in one table made from the engine's.

``OPTIONS`` maps each keyword to an :class:`Option`: first the filter's
settings, in the order of the engine's settings table
(``vtkHemisphereRadiosity.GetSettingsTable()``, read once at import; the
rows of core/include/hemirad/settings.h), then the Python-only options
(``materials``, ``progress``). ``hemirad.solve``, ``pipeline.solve`` and the
command line (its flags, help text and checks) are all made from it, so an
option has one default, one range and one doc everywhere.

An option of the engine's table sets the filter property of its name
(``Set<Name>(value)``; a choice by its index in ``choices``; an id list by
``SetNumberOf<Name>(n)`` and ``Set<Name without the s>(i, id)``).
"""
import json
import math
import numbers
import os

from .HemiRadFilters import vtkHemisphereRadiosity
from .errors import PipelineError


class OptionError(PipelineError):
    """An option's value of the wrong type or outside its range (the message
    names the option, the value and what it accepts)."""


class OptionTypeError(OptionError, TypeError):
    """An option's value of the wrong type (materials=42): an OptionError
    that is also a TypeError."""


def show(value, compact=False):
    """A value as help texts and messages write it: 'quoted' texts, 2^62 for
    huge powers of two, reals with 15 significant digits; compact: 1e9 for
    large round numbers."""
    if isinstance(value, str):
        return "'%s'" % value
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return str(value)
    if isinstance(value, numbers.Integral) and abs(value) >= 2 ** 53:
        for k in range(53, 65):
            if value == 2 ** k:
                return "2^%d" % k
            if value == 2 ** k - 1:
                return "2^%d - 1" % k
    if compact and abs(value) >= 1e6 and float("%.3g" % value) == value:
        return ("%.3g" % value).replace("e+0", "e").replace("e+", "e")
    if isinstance(value, numbers.Integral):
        return str(value)
    return "%.15g" % value


class Option:
    """One option: `keyword` (hemirad.solve's keyword; the command line's
    flag is "--" + it with '-' for '_'), `kind` ("integer", "real",
    "boolean", "choice", "text", "ids", or for Python-only options
    "materials", "callable"), `default`, the inclusive range `minimum` ..
    `maximum` (numbers and ids), `choices` (names, in value order), `group`,
    `advanced`, `unit`, a one-line `doc`, and `name`, the filter property it
    sets (None for a Python-only option)."""

    def __init__(self, keyword, kind, default, doc, name=None, minimum=None, maximum=None,
                 choices=(), group="", advanced=False, unit=""):
        self.keyword, self.kind, self.doc, self.name = keyword, kind, doc, name
        self.minimum, self.maximum, self.choices = minimum, maximum, tuple(choices)
        self.group, self.advanced, self.unit = group, advanced, unit
        self.default = self.check(choices[default] if kind == "choice" else default)

    @classmethod
    def from_row(cls, row):
        """An Option from a row of the engine's settings table (its JSON form)."""
        return cls(row["keyword"], row["kind"], row["default"], row["doc"], name=row["name"],
                   minimum=row["minimum"], maximum=row["maximum"], choices=row["choices"],
                   group=row["group"], advanced=row["advanced"], unit=row["unit"])

    def __repr__(self):
        return "Option(%s, %s, default %s)" % (self.keyword, self.kind, show(self.default))

    @property
    def flag(self):
        """The command line's flag: --max-level for max_level."""
        return "--" + self.keyword.replace("_", "-")

    # --- What it accepts ------------------------------------------------

    def accepted(self):
        """What the option accepts, as help texts and error messages say it."""
        span = "[%s, %s]" % (show(self.minimum, True), show(self.maximum, True))
        return {
            "integer": "an integer in " + span,
            "real": "a number in " + span,
            "boolean": "True or False",
            "choice": "one of " + ", ".join(self.choices),
            "text": "a text",
            "ids": "a list of cell ids, each an integer in " + span,
            "materials": "None, a material file's path (str or os.PathLike), a dict of its "
                         "form or a hemirad.materials.MaterialFile",
            "callable": "None or a callable",
        }[self.kind]

    def shown_default(self):
        """The default as the help text writes it."""
        if self.kind == "boolean":
            return "on" if self.default else "off"
        if self.kind in ("choice", "text"):
            return self.default
        if self.default is None or self.default == []:
            return "none"
        return show(self.default)

    def help(self, python=False):
        """One line: the doc, the unit, what is accepted and the default (a
        boolean's as on/off for a flag, as True/False for python)."""
        if self.kind == "boolean" and python:
            return "%s (True or False; default %s)" % (self.doc, self.default)
        if self.kind in ("boolean", "text"):
            return "%s (default %s)" % (self.doc, self.shown_default())
        unit = self.unit + "; " if self.unit else ""
        return "%s (%s%s; default %s)" % (self.doc, unit, self.accepted(), self.shown_default())

    def check(self, value, label=None):
        """`value` in the option's own type (int, float, bool, a choice's
        name, str, a list of ints); raises OptionError '<label> is <value>;
        it must be <accepted>' (label: the keyword unless given)."""
        try:
            return _CONVERT[self.kind](self, value)
        except (TypeError, ValueError) as e:
            error = OptionTypeError if isinstance(e, TypeError) else OptionError
            raise error("%s is %s; it must be %s"
                        % (label or self.keyword, show(value), self.accepted())) from None

    def parse(self, text):
        """A command-line word as a value for check(): integers also as 1e6
        (a whole number) and, for counts (integers without a unit), with a
        suffix k, M or G (500k, 2M, 1.5G); ids as 5,100. Raises ValueError
        saying why."""
        if self.kind == "integer":
            return _whole_number(text, suffixes=not self.unit)
        if self.kind == "real":
            try:
                return float(text)
            except ValueError:
                raise ValueError("'%s' is not a number" % text) from None
        if self.kind == "ids":
            try:
                return [_whole_number(v) for v in text.split(",") if v.strip()]
            except ValueError:
                raise ValueError("'%s' is not a comma-separated list of cell ids" % text) from None
        return text

    def word_type(self):
        """argparse's type= for the option's flag: parse(), its errors as
        argparse's own ('argument --rays: '1.5' is not a whole number')."""
        import argparse

        def convert(text):
            try:
                return self.parse(text)
            except ValueError as e:
                raise argparse.ArgumentTypeError(str(e)) from None
        convert.__name__ = self.kind
        return convert

    # --- The filter property ----------------------------------------------

    def set_on(self, f, value):
        """Sets the filter property `name` of vtkHemisphereRadiosity `f`."""
        if self.kind == "ids":
            getattr(f, "SetNumberOf" + self.name)(len(value))
            set_one = getattr(f, "Set" + self.name[:-1])
            for i, v in enumerate(value):
                set_one(i, v)
        elif self.kind == "choice":
            getattr(f, "Set" + self.name)(self.choices.index(value))
        else:
            getattr(f, "Set" + self.name)(value)

    def value_on(self, f):
        """The property's value on filter `f`, as check() returns it (an id
        list: its length only, as [None] * n)."""
        if self.kind == "ids":
            return [None] * getattr(f, "GetNumberOf" + self.name)()
        value = getattr(f, "Get" + self.name)()
        if self.kind == "choice":
            return self.choices[value]
        return bool(value) if self.kind == "boolean" else value


#: Count suffixes of the command line: 500k, 2M, 1.5G.
COUNT_SUFFIXES = {"k": 10 ** 3, "K": 10 ** 3, "M": 10 ** 6, "G": 10 ** 9}


def _whole_number(text, suffixes=False):
    """int(text), also for '1e6' and other whole numbers in float notation,
    and with `suffixes` for '2M', '500k', '1.5G' (COUNT_SUFFIXES); the
    value must be whole ('1.5' and '1.0005k' are refused)."""
    word = text.strip()
    scale = 1
    if suffixes and word[-1:] in COUNT_SUFFIXES:
        word, scale = word[:-1], COUNT_SUFFIXES[word[-1]]
    try:
        return int(word) * scale
    except ValueError:
        pass
    try:
        value = float(word)
    except ValueError:
        raise ValueError("'%s' is not a number" % text) from None
    if not math.isfinite(value):
        raise ValueError("'%s' is not a finite number" % text)
    # Exact for decimal words: 1.5G is 1500000000, not 1.5 * 1e9 in floats.
    from fractions import Fraction
    exact = Fraction(word) * scale
    if exact.denominator != 1:
        raise ValueError("'%s' is not a whole number" % text)
    return int(exact)


def _number(value):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(value)
    return value


def _in_range(opt, value):
    if not opt.minimum <= value <= opt.maximum:  # NaN is never in range
        raise ValueError(value)
    return value


def _integer(opt, value):
    value = _number(value)
    if not isinstance(value, numbers.Integral):
        if not math.isfinite(value) or not float(value).is_integer():
            raise ValueError(value)
    return _in_range(opt, int(value))


def _boolean(opt, value):
    if type(value).__name__ in ("bool", "bool_"):
        return bool(value)
    if isinstance(value, numbers.Integral) and value in (0, 1):
        return bool(value)
    raise TypeError(value)


def _choice(opt, value):
    if isinstance(value, str) and value in opt.choices:
        return value
    raise ValueError(value)


def _text(opt, value):
    if isinstance(value, str):
        return value
    raise TypeError(value)


def _ids(opt, value):
    if value is None:
        return []
    if isinstance(value, (str, bytes)):
        raise TypeError(value)
    return [_integer(opt, v) for v in value]


def _materials(opt, value):
    if value is None or isinstance(value, (str, dict)) or hasattr(value, "entries"):
        return value
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise TypeError(value)


def _callable(opt, value):
    if value is None or callable(value):
        return value
    raise TypeError(value)


_CONVERT = {"integer": _integer, "real": lambda o, v: _in_range(o, float(_number(v))),
            "boolean": _boolean, "choice": _choice, "text": _text, "ids": _ids,
            "materials": _materials, "callable": _callable}


# --- The table ------------------------------------------------------------

_ENGINE = json.loads(vtkHemisphereRadiosity.GetSettingsTable())

#: The filter's settings, in the engine's order.
SETTINGS = [Option.from_row(row) for row in _ENGINE["settings"]]

#: The strategy table's rows: name, value, subdivides, paper, doc.
STRATEGY_TABLE = sorted(_ENGINE["strategies"], key=lambda s: s["value"])

#: Strategy name -> the filter's Strategy value, in value order.
STRATEGIES = {s["name"]: s["value"] for s in STRATEGY_TABLE}

#: Options of hemirad.solve that are not filter settings.
PYTHON_ONLY = [
    Option("materials", "materials", None,
           "materials applied to a copy of the input: a material file or a dict such as "
           "{\"floor\": {\"reflectance\": 0.7}, \"lamp\": {\"emission\": [50, 40, 30]}} "
           "(emission in W/m^2; see hemirad.materials)", group="Materials"),
    Option("progress", "callable", None,
           "callable(fraction, text) called as the solve advances; returning True stops "
           "it (a partial result, Partial = 1)", group="Resources"),
]

#: keyword -> Option: every option of hemirad.solve.
OPTIONS = {o.keyword: o for o in SETTINGS + PYTHON_ONLY}


def resolve(given, caller="solve()"):
    """Every option's value: those of `given` (keyword -> value) checked and
    in their own type, the defaults for the others. Raises TypeError for an
    unknown keyword, OptionError for a value of the wrong type or range."""
    unknown = sorted(set(given) - set(OPTIONS))
    if unknown:
        raise TypeError("%s got unknown option(s) %s; the options are: %s"
                        % (caller, ", ".join(unknown), ", ".join(OPTIONS)))
    return {k: o.check(given.get(k, o.default)) for k, o in OPTIONS.items()}


def configure(f, settings):
    """Sets every filter setting of `settings` (resolve()'s dict) on the
    vtkHemisphereRadiosity `f`."""
    for opt in SETTINGS:
        opt.set_on(f, settings[opt.keyword])


def describe(indent="    ", width=78):
    """Every option of OPTIONS as 'keyword: help', wrapped (for docstrings)."""
    import textwrap
    return "\n".join(textwrap.fill("%s: %s" % (o.keyword, o.help(python=True)), width,
                                   initial_indent=indent, subsequent_indent=indent + "  ")
                     for o in OPTIONS.values())
