"""The batched simulation core: state layout, RK4 step/advance, trim, ``simulate`` -> Trajectory."""

from .core import PHYSICS_DT, Advanced, Records, advance, evaluate, sea_bound, step
from .simulate import Trajectory, simulate
from .state import CoreState, layout
from .trim import TrimResult, level_state, linearise, trim

__all__ = ["PHYSICS_DT", "Advanced", "CoreState", "Records", "Trajectory", "TrimResult", "advance", "evaluate",
           "layout", "level_state", "linearise", "sea_bound", "simulate", "step", "trim"]
