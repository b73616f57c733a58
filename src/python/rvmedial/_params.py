"""Keyword parameters as the options of ``rvmedial run``.

The options are the library's own (src/pipeline/options.cpp, through _core.options): a
keyword is an option's long name with dashes as underscores, and its value is passed as the
option's text, so that names, defaults, units and checks are those of the CLI.
"""

from __future__ import annotations

import os
import textwrap

from . import _core


def _python_name(option: str) -> str:
    return option.lstrip("-").replace("-", "_")


def parameters(cycle: bool = True) -> list[dict]:
    """Every keyword parameter: name, option, default (as text; "" when it has none), type,
    flag (takes True/False), multiple (takes a list), description (with its unit).

    cycle=True: those of ``run``; False: those of ``run_phase`` (a subset).
    """
    out = []
    for o in _core.options(cycle):
        d = dict(o)
        d["name"] = _python_name(o["option"])
        out.append(d)
    return out


def _index(cycle: bool) -> dict:
    return {p["name"]: p for p in parameters(cycle)}


def arguments(params: dict, cycle: bool) -> list[str]:
    """The command-line arguments for keyword parameters; TypeError for an unknown one."""
    known = _index(cycle)
    args: list[str] = []
    for key, value in params.items():
        if value is None:
            continue
        p = known.get(key)
        if p is None and isinstance(value, bool) and f"no_{key}" in known:
            p, value = known[f"no_{key}"], not value  # report=False is no_report=True
        if p is None:
            other = "" if cycle or key not in _index(True) else " (it is an option of run)"
            raise TypeError(f"unexpected keyword argument {key!r}{other}; "
                            "rvmedial.parameters() lists the parameters")
        if p["flag"]:
            if not isinstance(value, bool):
                raise TypeError(f"{key} takes True or False, not {value!r}")
            if value:
                args.append(p["option"])
            continue
        values = value if p["multiple"] and isinstance(value, (list, tuple)) else [value]
        for v in values:
            if isinstance(v, bool):
                raise TypeError(f"{key} takes a {p['type'].split(':')[0].lower()}, not {v!r}")
            args += [p["option"], os.fspath(v) if isinstance(v, os.PathLike) else str(v)]
    return args


def python_type(p: dict) -> str:
    """The parameter's type as a stub writes it."""
    if p["flag"]:
        return "bool"
    base = p["type"].split(":")[0].strip().upper()
    t = {"FLOAT": "float", "INT": "int", "UINT": "int", "NONNEGATIVE": "float"}.get(base, "str")
    if p["option"] == "--targets" or p["option"] == "--landmarks":
        t = "str | os.PathLike"
    return f"int | Sequence[int]" if p["multiple"] else t


def parameter_table(cycle: bool, indent: str = "") -> str:
    """One entry per parameter: name, type, default, description (for docstrings)."""
    lines = []
    for p in parameters(cycle):
        default = p["default"] if p["default"] != "" else ("False" if p["flag"] else "unset")
        lines.append(f"{indent}{p['name']} ({python_type(p)}, default {default}):")
        lines += textwrap.wrap(p["description"], 88 - len(indent) - 2,
                               initial_indent=indent + "  ", subsequent_indent=indent + "  ")
    return "\n".join(lines) + "\n"
