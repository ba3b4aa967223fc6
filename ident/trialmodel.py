"""A trial file's `model:` section: the estimates and given values of a generic ship kind
(docs/trial-files.md, "Your own ship"), validated for the loader (shipident.trials)."""

from .errors import short_repr
from .models.estimates import HULL_ESTIMATES, PROPELLER_ESTIMATES
from .models.generic import (
    CHOICES,
    GENERIC_KINDS,
    TEXT_PARTICULARS,
    component_particulars,
    kind_spec,
)
from .models.generic_waterjet import WATERJET_HULLS
from .models.ships import BUILTIN_KINDS, known_ships


def validate_model(v, raw, ship, particulars):
    """model: {hull, propeller (mmg only), values: {NAME: number | {value, source}}} of a
    generic kind (docs/trial-files.md, "Your own ship"), normalised with its defaults.

    A built-in ship built by a generic kind (shipident.models.ships.BUILTIN_KINDS) has the
    section in its own trial file, with `kind:` naming that kind; a user's file naming such a
    ship may give one too (its values replace the built-in ship's, shipident.ships). Any other
    built-in ship has none: {}. The particulars a generic kind needs are checked here too, so
    that every command refuses such a file before any work."""
    builtin_kind = None
    if ship not in GENERIC_KINDS:
        if raw is None or ship not in known_ships():
            # an unknown ship is refused with the known ships and kinds (shipident.ships)
            return {}
        builtin_kind = BUILTIN_KINDS.get(ship)
        if builtin_kind is None:
            v.fail("top level", "model", f"is for the generic kinds "
                   f"({', '.join(GENERIC_KINDS)}) and the built-in ships built by one "
                   f"({', '.join(BUILTIN_KINDS)}); ship {short_repr(ship)} is built by its own "
                   "code (its parameters: `shipident params SHIP`)")
        raw = dict(v.mapping(raw, "top level", "model"))
        kind = raw.pop("kind", builtin_kind)
        if kind != builtin_kind:
            v.fail("model", "kind", f"ship {short_repr(ship)} is built by the generic kind "
                   f"{builtin_kind!r}, got {short_repr(kind)}")
        ship = builtin_kind
    spec = kind_spec(ship)
    raw = dict(v.mapping(raw if raw is not None else {}, "top level", "model"))
    if builtin_kind is None and raw.get("kind", ship) != ship:  # a built-in ship's copy
        v.fail("model", "kind", f"must be the file's ship kind {ship!r} or absent, got "
               f"{short_repr(raw['kind'])}")
    raw.pop("kind", None)
    unknown = sorted(set(map(str, raw)) - set(spec["keys"]))
    if unknown:
        v.fail("model", None, f"unknown keys {short_repr(unknown)} (known for ship kind "
               f"{ship!r}: {', '.join(spec['keys'])})")
    model = dict(spec["defaults"])
    for key, known in (("hull", spec.get("hulls", HULL_ESTIMATES)),
                       ("propeller", PROPELLER_ESTIMATES)):
        if key in spec["keys"] and raw.get(key) is not None:
            if raw[key] not in known:
                v.fail("model", key, f"unknown {key} {short_repr(raw[key])} (known: "
                       f"{', '.join(known)})")
            model[key] = raw[key]
    if "hulls" in spec["keys"] and raw.get("hulls") is not None:
        if raw["hulls"] not in WATERJET_HULLS or isinstance(raw["hulls"], bool):
            v.fail("model", "hulls", f"must be one of {WATERJET_HULLS}, got "
                   f"{short_repr(raw['hulls'])}")
        model["hulls"] = raw["hulls"]
    components = spec.get("components", {})
    for key, (needed, optional) in components.items():
        if raw.get(key) is not None:
            model[key] = _component(v, raw[key], key, needed, optional, components)
    given = component_particulars(ship, model)
    for name in sorted(set(given) & set(particulars)):
        comp = "rudder" if name in component_particulars(ship, {"rudder": model.get("rudder")}) \
            else "plant"
        v.fail("model", comp, f"gives particular {name!r}, which particulars gives too "
               "(give it in one place)")
    particulars = {**dict.fromkeys(given), **particulars}
    # a plant (ship: mmg) changes the parameters and, with hull seed001, the particulars needed
    plant = spec.get("with_plant") if model.get("plant") else None
    names = plant["names"] if plant else spec["names"]
    values = {}
    for name, entry in v.mapping(raw.get("values") or {}, "model", "values").items():
        fld = f"values.{name}"
        if str(name) not in names:
            v.fail("model", fld, f"ship kind {ship!r} has no parameter "
                   f"{short_repr(str(name))} (known: {', '.join(names)})")
        if isinstance(entry, dict):
            bad = sorted(set(map(str, entry)) - {"value", "source"})
            if bad:
                v.fail("model", fld, f"unknown keys {bad} (value, source)")
            value = v.number(v.require(entry, "value", f"model: {fld}"), "model",
                             f"{fld}.value")
            source = v.text(entry.get("source"), "model", f"{fld}.source", required=False)
        else:
            value, source = v.number(entry, "model", fld), None
        values[str(name)] = {"value": value, "source": source}
    model["values"] = values
    if builtin_kind is not None:  # only what the file gives: the rest is the built-in ship's
        return {"kind": builtin_kind, "values": values,
                **{k: model[k] for k in ("hull", "propeller", "hulls", *components)
                   if k in raw}}
    propeller = model.get("propeller")
    extra = spec["by_propeller"].get(propeller, ())
    # the particulars a hull count needs (ship: waterjet, hulls: 1 has no demihulls)
    required = spec.get("by_hulls", {}).get(model.get("hulls"), spec["required"])
    either = spec["either"]
    if plant:
        if propeller == plant["no_propeller"]:
            v.fail("model", "plant", f"the plant's controllable-pitch propeller is a B-series "
                   f"blade (model.propeller b_series), not {propeller}")
        required = plant["required_by_hull"].get(model.get("hull"), plant["required"])
        either = () if model.get("hull") in plant["required_by_hull"] else either
    elif model.get("hull") in set(spec.get("hulls", ())) - set(HULL_ESTIMATES):
        v.fail("model", "hull", f"hull {model['hull']} needs a plant (model.plant)")
    for name in list(required) + list(extra):
        if name not in particulars:
            why = f" with model.propeller {propeller}" if name in extra else ""
            v.fail("particulars", name, f"is required by ship kind {ship!r}{why}")
    for group in either:
        if not any(k in particulars for k in group):
            v.fail("particulars", group[0], f"one of {', '.join(group)} is required by ship "
                   f"kind {ship!r}")
    if propeller == "quadratic":
        missing = [k for k in ("k_0", "k_1", "k_2") if k not in values]
        if missing:
            v.fail("model", "values", f"model.propeller quadratic needs "
                   f"{', '.join(missing)} (K_T = k_0 + k_1 J + k_2 J^2)")
    return model


def _component(v, raw, key, needed, optional, components):
    """A component's particulars ({name: number or text}): one line naming the component's
    known particulars for an unknown one, and the missing particular."""
    raw = v.mapping(raw, "model", key)
    known = (*needed, *optional)
    bad = sorted(set(map(str, raw)) - set(known))
    if bad:
        v.fail("model", f"{key}.{bad[0]}", f"unknown particular of the component {key} "
               f"(known: {', '.join(known)}; components: {', '.join(components)})")
    out = {}
    for name in needed:
        if name not in raw:
            v.fail("model", key, f"the component {key} needs its particular {name!r} "
                   f"(particulars: {', '.join(known)})")
        out[name] = (v.text(raw[name], "model", f"{key}.{name}") if name in TEXT_PARTICULARS
                     else v.number(raw[name], "model", f"{key}.{name}"))
    for name in optional:
        if name in raw and name != "source":
            out[name] = (v.text(raw[name], "model", f"{key}.{name}") if name in TEXT_PARTICULARS
                         else v.number(raw[name], "model", f"{key}.{name}"))
    for name, choices in CHOICES.items():
        if name in out and key == "plant" and out[name] not in choices:
            v.fail("model", f"{key}.{name}", f"must be one of {', '.join(choices)}, got "
                   f"{short_repr(out[name])}")
    for name in ("power_kW", "rpm"):
        if key == "plant" and out[name] <= 0:
            v.fail("model", f"{key}.{name}", f"must be positive, got {out[name]:g}")
    if out.get("force_kN", 1.0) <= 0:
        v.fail("model", f"{key}.force_kN", f"must be positive, got {out['force_kN']:g}")
    if "source" in raw:
        out["source"] = v.text(raw["source"], "model", f"{key}.source", required=False)
    return out
