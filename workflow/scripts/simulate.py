"""One simulation job: the run's flat parameters (its slice of the config) -> one netCDF file."""
import os

# Before numba is imported: two jobs share two cores, so neither may start a thread pool.
os.environ["NUMBA_NUM_THREADS"] = "1"

import sys
import time

started = time.perf_counter()
log = open(snakemake.log[0], "w", buffering=1)
sys.stdout = sys.stderr = log

from saltation.output.netcdf import write_netcdf
from saltation.parameters import RunParameters
from saltation.provenance import engine_source_hash
from saltation.simulation import run_simulation

if engine_source_hash() != snakemake.params.engine:
    # The engine changed between planning and running this job: the file would carry a hash the
    # workflow did not plan for, and the next run would redo it anyway.
    raise RuntimeError(f"engine source changed while the workflow ran (planned {snakemake.params.engine[:12]}, "
                       f"found {engine_source_hash()[:12]}); rerun snakemake")

params = RunParameters.from_dict(dict(snakemake.params.run))
imported = time.perf_counter()
ds = run_simulation(params)
simulated = time.perf_counter()
ds.attrs["workflow_rule"] = "simulate"
ds.attrs["workflow_output"] = str(snakemake.output[0])
ds.attrs["workflow_import_seconds"] = imported - started
write_netcdf(ds, snakemake.output[0])
row = ds.sel(stage="group")
d = params.grain_diameter
print(f"{params.bed_model} tau*={params.shields:g} seed={params.seed}: {int(row.saltations)} saltations, "
      f"{int(row.n_grains)} grains, {float(row.simulated_time):.1f} s simulated ({row.attrs.get('group_stop_reason', ds.attrs['group_stop_reason'])}), "
      f"mean length {float(row.mean_saltation_length) / d:.2f} d, height {float(row.mean_saltation_height) / d:.3f} d")
print(f"wall: imports {imported - started:.2f} s, simulation {simulated - imported:.2f} s, "
      f"write {time.perf_counter() - simulated:.2f} s")
