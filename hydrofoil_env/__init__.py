"""hydrofoil-env: foilborne seakeeping of fully-submerged-foil hydrofoil ships."""

__version__ = "0.1.0"
