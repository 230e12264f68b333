"""A person with a tape measure: answers calibration prompts from the simulator's truth file."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from p2cfg.calibrate import Settings, calibrate
from p2cfg.sim.kinematics import Physics
from p2cfg.sim.protocol_sim import VirtualClock, share
from p2cfg.sim.robot import SimRobot


def last_pose(truth: Path) -> tuple[float, float, float]:
    lines = truth.read_text().splitlines()
    data = json.loads(lines[-1])
    return data["x"], data["y"], data["th"]


def measure(start: tuple[float, float, float], end: tuple[float, float, float]) -> dict[str, float]:
    """What a tape measure says about the way from ``start`` to ``end`` (start's frame)."""
    x0, y0, th0 = start
    dx, dy = end[0] - x0, end[1] - y0
    c, s = math.cos(math.radians(th0)), math.sin(math.radians(th0))
    return {"distance": math.hypot(dx, dy), "forward": dx * c + dy * s,
            "lateral": -dx * s + dy * c, "turn": end[2] - th0}


@dataclass
class TapeMeasure:
    """Answers each prompt with the truth since the last answer (the robot's start mark)."""

    truth: Path
    start: tuple[float, float, float] = (0.0, 0.0, 0.0)
    answers: list[str] = field(default_factory=list)
    #: answer this instead of the truth (a mis-read tape)
    wrong: str | None = None

    def mark(self) -> None:
        self.start = last_pose(self.truth) if self.truth.exists() else (0.0, 0.0, 0.0)

    def __call__(self, prompt: str) -> str:
        assert "measured" in prompt
        got = measure(self.start, last_pose(self.truth))
        if "lateral" in prompt:
            value = got["lateral"]
        elif "distance" in prompt:
            value = got["distance"]
        else:
            value = abs(got["turn"])
        self.mark()
        text = self.wrong if self.wrong is not None else f"{value:.1f}"
        self.answers.append(text)
        return text


@dataclass
class Bench:
    """A simulated robot on virtual time, its truth file and a tape measure."""

    robot: SimRobot
    url: str
    tape: TapeMeasure
    said: list[str] = field(default_factory=list)

    @classmethod
    def make(cls, tmp: Path, physics: Physics, **overrides: object) -> Bench:
        truth = tmp / "truth.jsonl"
        robot = SimRobot("p3dx-sh", physics=physics, truth=str(truth), keep_working=True,
                         overrides=dict(overrides) or None)
        return cls(robot, share(robot, clock=VirtualClock()), TapeMeasure(truth))

    def run(self, steps: list[str], **settings: object) -> object:
        self.tape.mark()
        options = Settings(allow_motion=True, **settings)  # type: ignore[arg-type]
        return calibrate(self.url, steps, options, ask=self.tape, say=self.said.append)

    def check_straight(self, mm: int = 2000) -> dict[str, float]:
        self.tape.mark()
        start = self.tape.start
        self.run(["check"], distance=mm)
        return measure(start, last_pose(self.tape.truth))

    def check_turn(self, turns: int = 1) -> float:
        self.tape.mark()
        start = self.tape.start
        self.run(["check"], turns=turns, check_turn=True)
        return measure(start, last_pose(self.tape.truth))["turn"]
