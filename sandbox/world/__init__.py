"""The open sandbox: compose a planar crash -- vehicles, walls, poles, occupants -- and run it
in Pymunk with the report's laws.

`Scene` (`scene.py`) is the validated scene file; `simulate` (`runner.py`) runs
it in a `SandboxSpace` (`space.py`), whose contacts are measured by
`geometry` and whose forces come from `reference.world` and
`reference.side_impact.laws`; `SandboxResult` (`result.py`) is what it returns,
`summary_text` the run in a few lines.
"""

from sandbox.world.result import SandboxResult, summary_text
from sandbox.world.runner import simulate
from sandbox.world.scene import Scene

__all__ = ["SandboxResult", "Scene", "simulate", "summary_text"]
