"""YAML documents read with limits: the trial-file loader's reader (data layer).

`yaml.safe_load` trusts its input: nine levels of ninefold aliases expand to 387 million
nodes (a "billion laughs"), a duplicated key silently keeps the last value, a nesting of
thousands of levels ends in a RecursionError, and an integer of 5000 digits in a ValueError.
`load_yaml` refuses each of these with a `YamlLimitError` that names the limit, and uses
libyaml's C parser (`yaml.CSafeLoader`, about six times faster on a 4 MB file) when PyYAML was
built with it, the pure-Python one otherwise; both get the same checks.
"""

import yaml
from yaml.constructor import ConstructorError

from .errors import short_repr

#: a document larger than this is refused before it is parsed (characters)
MAX_CHARS = 16_000_000
#: deepest nesting of mappings and lists
MAX_DEPTH = 64
#: nodes of the document with every alias expanded (a trial file of 200 trials has ~20 000)
MAX_NODES = 2_000_000
#: digits of an integer (a float has at most 17 significant ones)
MAX_INT_DIGITS = 100

_BASE = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_MERGE = "tag:yaml.org,2002:merge"

class YamlLimitError(yaml.YAMLError):
    """A document that breaks one of the limits (its message names the limit)."""


class _Checks:
    """The duplicate-key check and the limits, mixed into the C or the Python loader."""

    def construct_document(self, node):
        _check_graph(node)
        return super().construct_document(node)

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, _ in node.value:
                if key_node.tag == _MERGE:
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    hash(key)
                except TypeError:
                    raise ConstructorError(None, None, "a mapping key is not a name",
                                           key_node.start_mark) from None
                if key in seen:
                    raise ConstructorError(None, None,
                                           f"duplicate key {short_repr(key)} (each key once)",
                                           key_node.start_mark)
                seen.add(key)
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node):
        digits = sum(c.isdigit() for c in str(node.value))
        if digits > MAX_INT_DIGITS:
            raise ConstructorError(None, None, f"an integer of {digits} digits (at most "
                                   f"{MAX_INT_DIGITS})", node.start_mark)
        return super().construct_yaml_int(node)


class LimitedLoader(_Checks, _BASE):
    """`yaml.CSafeLoader` (or `SafeLoader`) with the limits of this module."""


class PyLimitedLoader(_Checks, yaml.SafeLoader):
    """The pure-Python `yaml.SafeLoader` with the same limits (where libyaml is missing)."""


for _loader in (LimitedLoader, PyLimitedLoader):
    _loader.add_constructor("tag:yaml.org,2002:int", _loader.construct_yaml_int)


def _check_graph(root):
    """Depth and expanded size of a composed node graph, each node visited once (sizes are
    memoised, so an alias bomb is measured without being expanded); a recursive alias is
    refused too."""
    size, depth = {}, {}
    stack = [(root, False)]
    active = set()
    while stack:
        node, done = stack.pop()
        key = id(node)
        children = _children(node)
        if done:
            active.discard(key)
            size[key] = 1 + sum(size[id(c)] for c in children)
            depth[key] = 1 + max((depth[id(c)] for c in children), default=0)
            if depth[key] > MAX_DEPTH:
                raise YamlLimitError(f"nests deeper than {MAX_DEPTH} levels")
            if size[key] > MAX_NODES:
                raise YamlLimitError(f"expands (with its aliases) to more than {MAX_NODES} "
                                     "nodes")
            continue
        if key in size:
            continue
        if key in active:
            raise YamlLimitError("has an alias that contains itself")
        active.add(key)
        if len(active) > MAX_DEPTH:
            raise YamlLimitError(f"nests deeper than {MAX_DEPTH} levels")
        stack.append((node, True))
        for child in children:
            if id(child) in active:
                raise YamlLimitError("has an alias that contains itself")
            if id(child) not in size:
                stack.append((child, False))


def _children(node):
    if isinstance(node, yaml.SequenceNode):
        return node.value
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []


def load_yaml(text: str, loader: type = LimitedLoader) -> object:
    """The single document in `text`, with the limits of this module.

    Parameters
    ----------
    text : str
        The document.
    loader : type
        `LimitedLoader` (C when available) or `PyLimitedLoader`.

    Returns
    -------
    object
        What `yaml.safe_load` would return.

    Raises
    ------
    yaml.YAMLError
        A document that is not valid YAML (with `problem_mark`), or `YamlLimitError` for one
        that breaks a limit.
    """
    if len(text) > MAX_CHARS:
        raise YamlLimitError(f"is larger than {MAX_CHARS} characters")
    try:
        return yaml.load(text, Loader=loader)  # noqa: S506 (a SafeLoader subclass)
    except RecursionError:
        raise YamlLimitError(f"nests deeper than {MAX_DEPTH} levels") from None
