"""Reading hyperparameter and sweep files, and parsing values given on the command line.

No ``eval()`` anywhere: rl-zoo's ``"dict(net_arch=[64, 64], activation_fn=nn.ReLU)"`` strings are
read as literals (:func:`parse_value`), and YAML floats like ``3e-4`` parse as numbers (PyYAML's
YAML 1.1 reads them as strings).
"""

from __future__ import annotations

import ast
import re
from pathlib import Path
from typing import Any

import yaml

from harness.cli.errors import ConfigError
from harness.records.run_record import read_yaml


class Loader(yaml.SafeLoader):
    """SafeLoader that also reads ``1e-3`` and ``4e5`` as floats (YAML 1.2 behaviour)."""


Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+][0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def load_yaml(path: Path) -> Any:
    """Read a hyperparameter or sweep file: :func:`harness.records.run_record.read_yaml` with the float-friendly loader.

    :raises ConfigError: naming the file when it is missing or not valid YAML.
    """
    return read_yaml(path, Loader)


_SAFE_NAMES = {"True": True, "False": False, "None": None}


def _literal(node: ast.AST, text: str) -> Any:
    if isinstance(node, ast.Constant):
        return node.value
    if isinstance(node, ast.List | ast.Tuple):
        return [_literal(e, text) for e in node.elts]
    if isinstance(node, ast.Dict):
        return {_literal(k, text): _literal(v, text) for k, v in zip(node.keys, node.values, strict=True) if k}
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        value = _literal(node.operand, text)
        if isinstance(value, int | float) and not isinstance(value, bool):
            return -value if isinstance(node.op, ast.USub) else value
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict" and not node.args:
        return {kw.arg: _literal(kw.value, text) for kw in node.keywords if kw.arg is not None}
    if isinstance(node, ast.Attribute):
        # rl-zoo writes activation_fn=nn.ReLU; keep the class *name*, resolved by a whitelist later.
        return node.attr
    if isinstance(node, ast.Name) and node.id in _SAFE_NAMES:
        return _SAFE_NAMES[node.id]
    raise ConfigError(
        f"unsupported expression {ast.unparse(node)!r} in {text!r}: only literals, dict(...) and nn.<Name>"
    )


def parse_value(text: str) -> Any:
    """Parse a value given on the command line, without ``eval``.

    ``dict(net_arch=[64, 64], activation_fn=nn.ReLU)`` (rl-zoo style) is read as a literal with
    class names kept as strings; anything else is read as YAML (``1e-3``, ``[1, step]``,
    ``{net_arch: [64]}``, ``true``, ``lin_3e-4``).

    :raises ConfigError: for a ``dict(...)`` string that holds anything but literals.
    """
    stripped = text.strip()
    if stripped.startswith("dict("):
        try:
            tree = ast.parse(stripped, mode="eval")
        except SyntaxError:
            raise ConfigError(f"cannot parse {text!r}") from None
        return _literal(tree.body, text)
    try:
        return yaml.load(stripped, Loader=Loader)
    except yaml.YAMLError:
        return stripped


def parse_key_values(pairs: list[str] | None, flag: str) -> dict[str, Any]:
    """Parse ``key:value`` arguments (``-params``, ``--env-kwargs``) into a dict.

    :raises ConfigError: for an item without ``:``.
    """
    out: dict[str, Any] = {}
    for pair in pairs or []:
        key, sep, value = pair.partition(":")
        if not sep or not key:
            raise ConfigError(f"{flag} takes key:value pairs, got {pair!r}")
        out[key] = parse_value(value)
    return out
