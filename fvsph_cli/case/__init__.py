"""The case file: schema, loading, validation, ``--set`` overrides and the resolved case.

Public API: `CaseError`, `load_case`, `loads_case`, `apply_overrides`, `dump_case`.
"""

from typing import TYPE_CHECKING, Any

from .errors import CaseError

if TYPE_CHECKING:
    from .load import apply_overrides, dump_case, load_case, loads_case

__all__ = ["CaseError", "apply_overrides", "dump_case", "load_case", "loads_case"]


def __getattr__(name: str) -> Any:
    # Imported on first use so that `python -m fvsph_cli.case.schema` (which writes
    # docs/case-reference.md) runs without the package having imported the schema already.
    if name in __all__:
        from . import load

        return getattr(load, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
