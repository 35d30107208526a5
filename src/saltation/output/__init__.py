"""Exporters: the xarray Dataset of a run and its atomic netCDF file (I/O only, no physics)."""
