"""The craft: parameters (REF-70 and its canard variant), model arrays and numba force kernels."""

from .model import CraftModel, build_model
from .params import CraftParams, ref70, ref70_canard

__all__ = ["CraftModel", "CraftParams", "build_model", "ref70", "ref70_canard"]
