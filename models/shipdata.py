"""`ShipData`: what a ship builder takes, a ship's particulars as data (the data layer,
`shipident.ships`, makes it from the ship's trial file; `shipident.models.ships.build` hands it
to the builder)."""

from collections.abc import Mapping
from dataclasses import dataclass, field

from shipident.errors import UserError


@dataclass(frozen=True)
class ShipData:
    """What a builder needs to make a ship: its particulars, as data.

    Attributes
    ----------
    name : str
        The built-in ship or generic kind (the builder's key), e.g. ``"kvlcc2_l7"``, ``"mmg"``.
    title : str
        A one-line description for reports.
    particulars : Mapping[str, float | str]
        Particular name -> value, the unit in the name (``Lpp_m``, ``speed_kn``), with the
        changes of `case` applied.
    where : str
        Where the particulars come from, as parameter sources cite it
        (``"trialdata/roro1.yaml"``).
    case : int or None
        The ship's case (a retrofit variant), None for a ship without cases.
    cases : Mapping[int, str]
        Case number -> title, for ships that have cases.
    origins : Mapping[str, str]
        Particular name -> where its value came from: ``"file"`` (the trial file given) or
        ``"built-in"`` (the built-in ship's own file, for a particular a user's file omits);
        empty for a built-in ship's own file.
    sources : Mapping[str, str]
        Particular name -> where its value comes from, as the trial file gives it (its
        `source`, or ``"assumed: WHY"``), for the parameter sources that cite a particular;
        may be empty (then a source names the particular and `where`).
    model : Mapping
        A generic kind's `model:` section as the loader normalised it ({hull, propeller,
        values: {name: {value, source}}}); empty for a built-in ship.
    read : set
        The particulars read so far through ``data[key]`` and ``key in data`` (the data layer
        names the particulars no builder read).
    """

    name: str
    title: str
    particulars: Mapping = field(default_factory=dict)
    where: str = ""
    case: int | None = None
    cases: Mapping = field(default_factory=dict)
    origins: Mapping = field(default_factory=dict)
    model: Mapping = field(default_factory=dict)
    sources: Mapping = field(default_factory=dict)
    read: set = field(default_factory=set, compare=False, repr=False)

    def __getitem__(self, key):
        """The value of particular `key`; UserError naming the source if there is none."""
        self.read.add(key)
        try:
            return self.particulars[key]
        except KeyError:
            raise UserError(f"{self.where}: ship {self.name!r} has no particular {key!r}") from None

    def __contains__(self, key):
        self.read.add(key)
        return key in self.particulars
