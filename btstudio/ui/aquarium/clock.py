"""Fixed-rate simulation stepping decoupled from the frame rate (Qt-free).

Each frame the view tells the clock how much wall time passed; the clock says how many
fixed simulation steps to run (wall time × speed, in steps of ``dt``). A per-frame step
budget keeps a slow simulation from freezing the editor: when the budget is hit, the
backlog is dropped and simulated time runs slower than real time (``realtime_ratio``).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class SimClock:
    """Accumulates wall time and hands out whole simulation steps."""

    dt: float
    speed: float = 1.0
    playing: bool = True
    max_steps_per_frame: int = 8
    _accumulated: float = 0.0
    wall: float = 0.0
    simulated: float = 0.0

    def steps_for(self, wall_seconds: float) -> int:
        """Steps to run for ``wall_seconds`` of real time since the last frame."""
        wall_seconds = max(0.0, min(wall_seconds, 0.5))  # a stalled frame is not a backlog
        self.wall += wall_seconds
        if not self.playing:
            return 0
        self._accumulated += wall_seconds * self.speed
        steps = int(self._accumulated / self.dt + 1e-9)  # 0.25 + 0.25 ... must not lose a step
        if steps > self.max_steps_per_frame:
            steps = self.max_steps_per_frame
            self._accumulated = 0.0
        else:
            self._accumulated -= steps * self.dt
        self.simulated += steps * self.dt
        return steps

    @property
    def realtime_ratio(self) -> float:
        """Simulated seconds per wall second so far (1.0 = real time at speed 1)."""
        return self.simulated / self.wall if self.wall > 0 else 0.0

    def drop_backlog(self) -> None:
        """Forget accumulated time the simulation could not catch up with."""
        self._accumulated = 0.0
