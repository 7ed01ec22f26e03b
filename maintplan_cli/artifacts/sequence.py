"""``maintplan.sequence`` and ``maintplan.costmatrix`` (Eq. 8)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from maintplan_cli.artifacts.envelope import Envelope, Strict


class Step(Strict):
    id: str = Field(description="primitive id (or TSPLIB node number as a string)")
    travel: float = Field(description="travel cost from the previous step (or the start), s")
    tool_change: float = Field(default=0.0, description="tool-change cost before this step, s")
    cost: float = Field(description="travel + tool_change")


class SearchStats(Strict):
    expanded: int = 0
    generated: int = 0
    proved_by: str | None = None


class SequenceData(Strict):
    order: list[str]
    cost: float
    steps: list[Step] = Field(default_factory=list)
    solver: str
    optimal: bool
    lower_bound: float | None
    stats: SearchStats = Field(default_factory=SearchStats)
    source: Literal["mpset", "sop", "atsp"] = "mpset"
    start: list[float] | None = Field(default=None, description="robot start TCP position, world frame, m")


class Sequence(Envelope[SequenceData]):
    kind: Literal["maintplan.sequence"] = "maintplan.sequence"
    schema_version: Literal[1] = 1


class CostMatrixData(Strict):
    ids: list[str] = Field(description="row/column labels; 'start' first, then primitive ids")
    costs: list[list[float | None]] = Field(description="costs[i][j]: from ids[i] to ids[j]; None = no path")
    unit: Literal["s", "m"] = "s"


class CostMatrix(Envelope[CostMatrixData]):
    kind: Literal["maintplan.costmatrix"] = "maintplan.costmatrix"
    schema_version: Literal[1] = 1
