"""Saltation: Lagrangian bedload saltation over three bed models."""
__version__ = "0.1.0"
