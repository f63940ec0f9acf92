"""The Run record: what one Augment run places, from which library, on which furniture, into which
collection, with which global composition; :class:`augment_job.AugmentJob` takes it. The panel
builds it from its properties (:meth:`Run.from_props`). The CLI builds it from its parsed options,
so its settings reach the job as parsed (float64), and records it in the panel's properties of the
file it saves only after the run (:meth:`Run.write_to`), for that file's Redo and Clear.

Its fields carry the names of the panel's properties, so :mod:`gathering` reads either.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any, NamedTuple, Optional, Tuple

if TYPE_CHECKING:  # Settings is made from the compiled module's schema, which may be missing
    from .core.settings import Settings


class CompositionRow(NamedTuple):
    """One row of a composition, as the panel's rows are read: a class path and its share."""
    class_path: str
    weight: float


@dataclass(frozen=True)
class Run:
    settings: Settings
    library_source: str = "COLLECTION"  # COLLECTION, FOLDER or CATALOG, as the panel's choice
    library_collection: Optional[Any] = None  # a bpy collection
    library_folder: str = ""
    asset_library: str = ""
    asset_catalog: str = ""
    furniture_collection: Optional[Any] = None  # None: every visible mesh outside the library and the output
    output_collection: Optional[Any] = None  # None: the scene's "Clutter", made when the result is written
    default_composition: Tuple[CompositionRow, ...] = ()  # for untagged furniture; empty: the whole library

    @classmethod
    def from_props(cls, props) -> "Run":
        """The run the panel's properties (a scene's ``clutter``) describe."""
        return cls(
            settings=props.to_settings(),
            library_source=props.library_source,
            library_collection=props.library_collection,
            library_folder=props.library_folder,
            asset_library=props.asset_library,
            asset_catalog=props.asset_catalog,
            furniture_collection=props.furniture_collection,
            output_collection=props.output_collection,
            default_composition=tuple(CompositionRow(r.class_path, r.weight) for r in props.default_composition),
        )

    def write_to(self, props) -> None:
        """Records this run in the panel's properties (a scene's ``clutter``), as from_props reads them:
        the CLI does so in the file it saves, so that its Redo and Clear take the run's choices. The
        run itself never reads them back (its settings stay as parsed, in float64)."""
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "settings":
                props.from_settings(value)
            elif f.name == "default_composition":
                props.default_composition.clear()
                for path, weight in value:
                    row = props.default_composition.add()
                    row.class_path, row.weight = path, weight
            else:
                setattr(props, f.name, value)
