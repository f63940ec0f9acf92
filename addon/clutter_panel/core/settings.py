"""Run settings: one record for the panel and the CLI, validated by the core.

:class:`Settings` holds every parameter of a run. Its fields, defaults, labels, help and the
names of its choices are the native core's schema (``clutter_native.settings_schema()``), read
when Settings is first used, so importing this module needs no compiled module; only the amount
(count, volume), which the core leaves to its caller, is the add-on's own. A setting whose type is
a range (a (minimum, maximum) pair) is two fields, NAME_min and NAME_max. :meth:`Settings.validate`
returns every problem at once (the core's ``check_settings``, as messages naming the setting);
:meth:`analysis_kwargs` and :meth:`placement_kwargs` give the keywords of ``analyse_scene`` and
``place_clutter``.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any, Dict, List, Tuple

from .. import native  # the compiled module's loader, bpy-free like this package

AMOUNT_MODES = ("count", "volume")
# The add-on's own settings: name -> (default, label, help).
AMOUNT = {
    "amount_mode": ("count", "Amount",
                    "how the amount is given: count (a number of items) or volume (a total item volume)"),
    "count": (30, "Count", "how many items to place, split among the regions by their weight"),
    "volume": (0.01, "Volume (m\u00b3)",
               "total volume of the items' bounding boxes to place, in m\u00b3 (cubic metres at scene scale 1)"),
}
# A range's two fields: suffix, label suffix, what its help adds.
RANGE_PARTS = (("_min", " Min", "for the untidiest batches"), ("_max", " Max", "for the neatest batches"))
TYPES = {"real": float, "whole": int, "flag": bool, "choice": str}


@functools.lru_cache(maxsize=None)
def core_defaults() -> Dict[str, Any]:
    """The core's defaults, clutter_native.defaults(): "settings", "class", "tag", "region_override"."""
    return native.load().defaults()


@functools.lru_cache(maxsize=None)
def schema() -> Tuple[Dict[str, Any], ...]:
    """The settings the add-on offers: the core's schema's entries with a section, in its order."""
    return tuple(spec for spec in native.load().settings_schema() if spec["section"])


def spec(name: str) -> Dict[str, Any]:
    """The schema entry of setting ``name`` (a range's, for either of its fields)."""
    return next(s for s in schema() if name in fields_of(s))


def fields_of(spec: Dict[str, Any]) -> Tuple[str, ...]:
    """The Settings fields of a schema entry: its name, or a range's NAME_min and NAME_max."""
    if spec["type"] == "range":
        return tuple(spec["name"] + part[0] for part in RANGE_PARTS)
    return (spec["name"],)


def choices(name: str) -> Tuple[str, ...]:
    """The values of the choice ``name``, in the core's order (clutter_native.CHOICES)."""
    return tuple(native.load().CHOICES[name])


def __getattr__(name: str):
    if name == "Settings":  # made from the schema on first use, which needs the compiled module
        return _settings_class()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


class _Settings:
    """The methods of Settings; its fields are the schema's (see _settings_class)."""

    def validate(self) -> List[str]:
        """Every problem, as a message naming the setting; [] when all is well."""
        errors: List[str] = []
        if self.amount_mode not in AMOUNT_MODES:
            errors.append(f"amount_mode must be one of {AMOUNT_MODES}, not {self.amount_mode!r}")
        elif self.amount_mode == "count":
            if not (isinstance(self.count, int) and not isinstance(self.count, bool) and self.count >= 0):
                errors.append(f"count must be a whole number >= 0, not {self.count!r}")
        elif not (isinstance(self.volume, (int, float)) and math.isfinite(self.volume) and self.volume >= 0):
            errors.append(f"volume must be >= 0, not {self.volume!r}")
        return errors + list(native.load().check_settings(self._keywords(schema(), cast=False)))

    def check(self) -> "_Settings":
        errors = self.validate()
        if errors:
            raise ValueError("; ".join(errors))
        return self

    def _keywords(self, specs, cast=True) -> Dict[str, Any]:
        """The module's keywords of ``specs``: a range as a pair, each cast to its type with ``cast``."""
        kw = {}
        for s in specs:
            values = [getattr(self, f) for f in fields_of(s)]
            if cast:
                values = [int(v) if s["type"] == "range" else TYPES[s["type"]](v) for v in values]
            kw[s["name"]] = tuple(values) if s["type"] == "range" else values[0]
        return kw

    def analysis_kwargs(self) -> Dict[str, Any]:
        return self._keywords(s for s in schema() if s["scope"] == "analysis")

    def placement_kwargs(self) -> Dict[str, Any]:
        kw = self.analysis_kwargs()
        if self.amount_mode == "count":
            kw["count"] = int(self.count)
        else:
            kw["volume"] = float(self.volume)
        kw.update(self._keywords(s for s in schema() if s["scope"] == "placement"))
        return kw

    def to_dict(self) -> Dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: Dict[str, Any]) -> "_Settings":
        unknown = set(data) - {f.name for f in dataclasses.fields(cls)}
        if unknown:
            raise ValueError(f"unknown settings: {sorted(unknown)}")
        return cls(**data)


@functools.lru_cache(maxsize=None)
def _settings_class():
    fields = [(name, type(default), dataclasses.field(default=default)) for name, (default, _l, _h) in AMOUNT.items()]
    labels = {name: label for name, (_d, label, _h) in AMOUNT.items()}
    helps = {name: text for name, (_d, _l, text) in AMOUNT.items()}
    choice_text = {}
    for s in schema():
        if s["type"] == "range":
            for i, (suffix, label, text) in enumerate(RANGE_PARTS):
                name = s["name"] + suffix
                fields.append((name, int, dataclasses.field(default=s["default"][i])))
                labels[name], helps[name] = s["label"] + label, f"{s['help']}, {text}"
            continue
        fields.append((s["name"], TYPES[s["type"]], dataclasses.field(default=s["default"])))
        labels[s["name"]], helps[s["name"]] = s["label"], s["help"]
        if s["choices"]:
            choice_text[s["name"]] = {c["name"]: (c["label"], c["help"]) for c in s["choices"]}
    # HELP (the panel's tooltips and the CLI's --help), LABELS (the panel's) and CHOICE_TEXT (each
    # choice's label and tooltip, by its name) of every field: the schema's, so a setting is told once.
    namespace = {"HELP": helps, "LABELS": labels, "CHOICE_TEXT": choice_text}
    cls = dataclasses.make_dataclass("Settings", fields, bases=(_Settings,), namespace=namespace)
    cls.__module__ = __name__
    return cls
