# Found automatically by `snakemake` run from the repository root (workflow profile "default").
# Simulation jobs are `run:` blocks executed in threads of the Snakemake process: no interpreter
# start and no numba/xarray import per job (see workflow/scripts/simulation_job.py).
force-use-threads: true
