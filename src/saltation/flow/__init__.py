"""Flow models: each produces a FlowProfile (tabulated U(y)) that the engine interpolates."""

from .profile import FlowProfile, clear_water_profile, still_water_profile

__all__ = ["FlowProfile", "clear_water_profile", "still_water_profile"]
