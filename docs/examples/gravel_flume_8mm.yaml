# A user's gravel flume (issue 31; docs/study.md "A user's flume, end to end"): 8 mm gravel
# (s = 2.65) on a slope of 0.01 in water at 20 °C (nu = 1.004e-6 m2/s, rho = 998.2 kg/m3), four
# Shields numbers with the two-way coupled flow, two seeds. Merged over config.yaml:
#   snakemake -j2 --configfile docs/examples/gravel_flume_8mm.yaml
#   snakemake -j2 archive --configfile docs/examples/gravel_flume_8mm.yaml
# Everything not set here is config.yaml's (lists replace, mappings merge).
results_dir: results-gravel-8mm   # a study of its own, beside the paper's in results/

archive:
  name: gravel-flume-8mm           # the study's name on its figures, datasets and deposit record
metadata:
  id_prefix: gravel-flume-8mm

physics:
  grain_diameter: 0.008            # 8 mm gravel
  specific_gravity: 2.65
  energy_slope: 0.01
  kinematic_viscosity: 1.004e-6    # water at 20 °C

mixed_flow:
  fluid_density: 998.2             # water at 20 °C (every run's fluid, not only the coupled runs')
  seeds: 2

sweep:
  shields: [0.05, 0.08, 0.12, 0.2]
  seeds: 2

calibration:
  seeds: 2                         # Figs. 7-8's runs, at the sweep's tau* nearest the paper's 0.23 (0.2)

calibration_fits:                  # `snakemake -j2 calibration_fits --configfile docs/examples/gravel_flume_8mm.yaml`
  seeds: 1
  grid: 4
  fits:
    - name: gravel-regular         # the regular bed's (e, f) from the flume's hop heights and velocities
      bed_model: regular
      # measured targets: quantity, tau*, value, uncertainty (one standard deviation), their datum in
      # the file's header; here Sklar & Dietrich's relations stand in for the flume's own data
      targets: workflow/calibration/sklar_dietrich_2004_gravel_flume.csv
      # run lengths for an 8 mm grain: at one tau* a hop lasts 1.25 times the worked example's (5 mm,
      # s = 2.6; in proportion to sqrt(d / ((s - 1) g))), and the group over the 100 d bed holds fewer
      # grains (11 at tau* 0.08, 34 at 0.2): in 8 s the median candidate made 290-830 of its 3000 saltations.
      # 60 s is the limit; the runs stop at their 3000 saltations, after 2 s of wall time each
      parameters: {pilot_spinup_hops: 10, pilot_saltations: 300, group_target_saltations: 3000, group_max_time: 60.0,
                   checkpoint_interval: 0.25, domain_length_over_d: 100}
