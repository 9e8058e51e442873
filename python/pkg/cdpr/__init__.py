"""cdpr: planar cable-driven parallel robots with a transmission matrix, from Python.

The same Rust core as the ``cdpr`` command and the page (numpy in and out): the design file's
JSON is the model, every call goes to the functions the command calls, and the answers are
the command's to the bit.

    >>> import cdpr
    >>> d = cdpr.preset("fig3a")                # or cdpr.Design(dict | path | JSON text)
    >>> ev = d.evaluate(nx=128, ny=128)         # cdpr eval --nx 128 --ny 128 --maps
    >>> ev.global_["gdi"], ev.dexterity.shape   # the global indices; (ny, nx) float64 maps
    >>> p = d.pose(0.0, 0.1)                    # cdpr pose: p.A, p.J, p.K, p.indices, p.forces
    >>> mo = cdpr.preset("payload3b-move").motion()          # cdpr motion: mo.t, mo.tensions
    >>> found = cdpr.preset("synth3b").synthesise(evaluations=2000)   # cdpr synth
    >>> top = cdpr.explore(d, actuators=4, shard=(0, 2))   # cdpr explore --shard 1/2
    >>> best = cdpr.merge([top, cdpr.explore(d, actuators=4, shard=(1, 2))])

- Design: the model (validated); preset(name), presets(); Design.from_link(link).
- Design.evaluate -> Evaluation, Design.pose -> Pose, Design.motion -> Motion (a trajectory's
  samples as arrays), Design.synthesise -> Synthesis (anchors and C for a requirement).
- explore, merge, candidates: the design explorer, shardable over processes or machines.
- DesignError (a ValueError): what is wrong, with the field it is about (``e.field``).
"""

from ._support import DesignError
from ._cdpr import (
    Design,
    Evaluation,
    Motion,
    Pose,
    Synthesis,
    __version__,
    candidates,
    explore,
    merge,
    preset,
    presets,
)

__all__ = [
    "Design",
    "DesignError",
    "Evaluation",
    "Motion",
    "Pose",
    "Synthesis",
    "__version__",
    "candidates",
    "explore",
    "merge",
    "preset",
    "presets",
]
