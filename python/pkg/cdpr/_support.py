"""Pure-Python helpers of the native module: the exception type and the dict -> JSON step."""

from __future__ import annotations

import json
from typing import Any, Optional


class DesignError(ValueError):
    """A design, a pose or an argument the core cannot use.

    ``str(e)`` is the message ``cdpr`` prints on standard error (without ``cdpr:``): it names
    the field and says what to change. The attributes carry the same as data:

    - ``field``: the design-file path of the field (e.g. ``"cables[1].base[0]"``,
      ``"workspace.nx"``), or the Python argument (``"over"``, ``"rank"``, ``"shard"``...);
      None when the message names no field (e.g. a pose where a cable has zero length);
    - ``message``: the whole message;
    - ``cable``, ``actuator``: the cable or actuator (from 0) it is about, when the field alone
      does not say it; else None.

    A subclass of ValueError; it pickles with its attributes (e.g. back from a worker).
    """

    __module__ = "cdpr"  # shown and pickled as cdpr.DesignError

    def __init__(
        self,
        message: str,
        field: Optional[str] = None,
        cable: Optional[int] = None,
        actuator: Optional[int] = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.field = field
        self.cable = cable
        self.actuator = actuator

    def __reduce__(self):  # keeps the attributes through pickle
        return (type(self), (self.message, self.field, self.cable, self.actuator))


def _plain(value: Any) -> Any:
    """numpy scalars and arrays as Python numbers and lists, for json.dumps."""
    tolist = getattr(value, "tolist", None)
    if callable(tolist):
        return tolist()
    raise TypeError(f"{type(value).__name__} is not a JSON value")


def json_text(value: Any) -> str:
    """The JSON text of a dict (or list) given as a model or a part; numpy values allowed."""
    return json.dumps(value, default=_plain)
