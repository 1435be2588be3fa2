"""The paper's automatic control system (ACS) as a pure, batched control law."""

from .acs import NS_ACS, TUNINGS, AcsParams, acs_command, acs_params, acs_reset, bank_command

__all__ = ["NS_ACS", "TUNINGS", "AcsParams", "acs_command", "acs_params", "acs_reset", "bank_command"]
