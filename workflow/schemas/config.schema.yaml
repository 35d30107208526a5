# JSON schema (in YAML) of config.yaml; additionalProperties: false everywhere so that a
# misspelled key is named in the error.
$schema: https://json-schema.org/draft/2020-12/schema
description: config.yaml of the saltation study (see README, The study pipeline)
type: object
additionalProperties: false
properties:
  archive:
    type: object
    additionalProperties: false
    properties:
      name:
        type: string
        pattern: ^[A-Za-z0-9._-]+$
      include_runs:
        type: boolean
    required:
    - name
    - include_runs
  physics:
    type: object
    additionalProperties: false
    properties:
      grain_diameter:
        type: number
        exclusiveMinimum: 0
        description: d, m
      specific_gravity:
        type: number
        exclusiveMinimum: 1
        description: s
      gravity:
        type: number
        exclusiveMinimum: 0
        description: g, m s-2
      kinematic_viscosity:
        type: number
        exclusiveMinimum: 0
        description: nu, m2 s-1
      drag_coefficient_inf:
        type: number
        exclusiveMinimum: 0
        description: C_D infinity
      added_mass_coefficient:
        type: number
        minimum: 0
        description: C_M
      shape_factor_2d:
        type: number
        exclusiveMinimum: 0
        description: A2
      shape_factor_3d:
        type: number
        exclusiveMinimum: 0
        description: A3
      energy_slope:
        type: number
        exclusiveMinimum: 0
        description: I_e
      von_karman:
        type: number
        exclusiveMinimum: 0
        description: kappa
      roughness_over_d:
        type: number
        exclusiveMinimum: 0
        description: k_s / d
      theoretical_bed_over_d:
        type: number
        minimum: 0
        description: y_r / d
      critical_shields:
        type: number
        minimum: 0
        description: tau*_c
      particle_restitution_tangential:
        type: number
        minimum: 0
        maximum: 1
        description: e_p
      particle_restitution_normal:
        type: number
        minimum: 0
        maximum: 1
        description: f_p
    required:
    - grain_diameter
    - specific_gravity
    - gravity
    - kinematic_viscosity
    - drag_coefficient_inf
    - added_mass_coefficient
    - shape_factor_2d
    - shape_factor_3d
    - energy_slope
    - von_karman
    - roughness_over_d
    - theoretical_bed_over_d
    - critical_shields
    - particle_restitution_tangential
    - particle_restitution_normal
    description: MODEL.md section 2
  geometry:
    type: object
    additionalProperties: false
    properties:
      domain_length_over_d:
        type: integer
        minimum: 10
        description: L / d, whole diameters
      slice_width_over_d:
        type: number
        exclusiveMinimum: 0
        description: B / d
    required:
    - domain_length_over_d
    - slice_width_over_d
  hops:
    type: object
    additionalProperties: false
    properties:
      min_hop_height_over_d:
        type: number
        minimum: 0
        description: h_min / d
      deposition_speed_factor:
        type: number
        exclusiveMinimum: 0
      max_contacts_without_saltation:
        type: integer
        minimum: 1
      launch_speed_over_ustar:
        type: number
        exclusiveMinimum: 0
    required:
    - min_hop_height_over_d
    - deposition_speed_factor
    - max_contacts_without_saltation
    - launch_speed_over_ustar
  bed_models:
    type: object
    additionalProperties: false
    properties:
      temporarily_set:
        type: object
        additionalProperties: false
        properties:
          bed_restitution_tangential: &id001
            type: number
            minimum: 0
            maximum: 1
            description: e, tangential
          bed_restitution_normal: &id002
            type: number
            minimum: 0
            maximum: 1
            description: f, normal
          collision_level_over_d:
            type: number
            exclusiveMinimum: 0
            description: y_c / d
          virtual_grain_memory:
            type: number
            minimum: 0
            description: s
        required:
        - bed_restitution_tangential
        - bed_restitution_normal
        - collision_level_over_d
        - virtual_grain_memory
      regular:
        type: object
        additionalProperties: false
        properties:
          bed_restitution_tangential: *id001
          bed_restitution_normal: *id002
        required:
        - bed_restitution_tangential
        - bed_restitution_normal
      irregular:
        type: object
        additionalProperties: false
        properties:
          bed_restitution_tangential: *id001
          bed_restitution_normal: *id002
          repose_angle_deg:
            type: number
            exclusiveMinimum: 0
            maximum: 90
            description: theta_b
          bed_height_std_over_d:
            type: number
            exclusiveMinimum: 0
            description: sigma_d / d
        required:
        - bed_restitution_tangential
        - bed_restitution_normal
        - repose_angle_deg
        - bed_height_std_over_d
    required:
    - temporarily_set
    - regular
    - irregular
  numerics:
    type: object
    additionalProperties: false
    properties:
      dt:
        type: number
        exclusiveMinimum: 0
        description: s
      pilot_spinup_hops:
        type: integer
        minimum: 1
      pilot_saltations:
        type: integer
        minimum: 1
      pilot_max_time:
        type: number
        exclusiveMinimum: 0
        description: s
      group_target_saltations:
        type: integer
        minimum: 1
      group_max_time:
        type: number
        exclusiveMinimum: 0
        description: s
      checkpoint_interval:
        type: number
        exclusiveMinimum: 0
        description: s
      convergence_tolerance:
        type: number
        exclusiveMinimum: 0
      convergence_checkpoints:
        type: integer
        minimum: 1
      max_grains:
        type: integer
        minimum: 1
      height_bin_over_d:
        type: number
        exclusiveMinimum: 0
      height_max_over_d:
        type: number
        exclusiveMinimum: 0
      flow_table_points:
        type: integer
        minimum: 100
    required:
    - dt
    - pilot_spinup_hops
    - pilot_saltations
    - pilot_max_time
    - group_target_saltations
    - group_max_time
    - checkpoint_interval
    - convergence_tolerance
    - convergence_checkpoints
    - max_grains
    - height_bin_over_d
    - height_max_over_d
    - flow_table_points
  mixed_flow:
    type: object
    additionalProperties: false
    description: MODEL.md section 8, passed only to mixed-flow runs
    properties:
      fluid_density:
        type: number
        exclusiveMinimum: 0
        description: rho, kg m-3
      coupling_relaxation:
        type: number
        exclusiveMinimum: 0
        maximum: 1
      coupling_tolerance:
        type: number
        exclusiveMinimum: 0
        description: in u*
      coupling_max_iterations:
        type: integer
        minimum: 1
      seeds:
        type: integer
        minimum: 1
        description: seeds 1..n of the coupled runs per (bed model, Shields number)
      numerics:
        type: object
        additionalProperties: false
        description: overrides of `numerics` for the coupled runs
        properties:
          group_target_saltations:
            type: integer
            minimum: 1
          group_max_time:
            type: number
            exclusiveMinimum: 0
          pilot_saltations:
            type: integer
            minimum: 1
    required:
    - fluid_density
    - coupling_relaxation
    - coupling_tolerance
    - coupling_max_iterations
    - seeds
    - numerics
  sweep:
    type: object
    additionalProperties: false
    properties:
      shields:
        type: array
        minItems: 1
        uniqueItems: true
        items:
          type: number
          exclusiveMinimum: 0
      seeds:
        type: integer
        minimum: 1
        description: seeds 1..n per point
    required:
    - shields
    - seeds
  calibration:
    type: object
    additionalProperties: false
    properties:
      shields:
        type: number
        exclusiveMinimum: 0
      seeds:
        type: integer
        minimum: 1
      cases:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          properties:
            bed_model:
              type: string
              enum:
              - temporarily_set
              - regular
              - irregular
            bed_restitution_tangential: *id001
            bed_restitution_normal: *id002
          required:
          - bed_model
          - bed_restitution_tangential
          - bed_restitution_normal
    required:
    - shields
    - seeds
    - cases
  analysis:
    type: object
    additionalProperties: false
    properties:
      bed_elevation:
        type: object
        additionalProperties: false
        properties:
          beds:
            type: integer
            minimum: 1
          first_seed:
            type: integer
            minimum: 0
          bin_over_d:
            type: number
            exclusiveMinimum: 0
          range_over_d:
            type: number
            exclusiveMinimum: 0
        required:
        - beds
        - first_seed
        - bin_over_d
        - range_over_d
      existence_density:
        type: object
        additionalProperties: false
        properties:
          low_quantile:
            type: number
            exclusiveMinimum: 0
            maximum: 0.5
          near_bed_band_over_d:
            type: number
            exclusiveMinimum: 0
        required:
        - low_quantile
        - near_bed_band_over_d
      velocity_pdf:
        type: object
        additionalProperties: false
        properties:
          min:
            type: number
          max:
            type: number
          bin_width:
            type: number
            exclusiveMinimum: 0
          mode_smoothing_bins:
            type: number
            minimum: 0
        required:
        - min
        - max
        - bin_width
        - mode_smoothing_bins
      claims:
        type: object
        additionalProperties: false
        properties:
          min_saltations:
            type: integer
            minimum: 0
          similar_relative:
            type: number
            exclusiveMinimum: 0
          marked_difference_relative:
            type: number
            exclusiveMinimum: 0
          sharp_drop_ratio:
            type: number
            exclusiveMinimum: 0
          trend_rank_correlation:
            type: number
            exclusiveMinimum: 0
            maximum: 1
          unchanged_relative:
            type: number
            exclusiveMinimum: 0
        required:
        - min_saltations
        - similar_relative
        - marked_difference_relative
        - sharp_drop_ratio
        - trend_rank_correlation
        - unchanged_relative
    required:
    - bed_elevation
    - existence_density
    - velocity_pdf
    - claims
  figures:
    type: object
    additionalProperties: false
    properties:
      dpi:
        type: integer
        minimum: 50
      fig07_cases:
        type: array
        minItems: 1
        items:
          type: string
      fig08_cases:
        type: array
        minItems: 1
        items:
          type: string
      fig13_shields:
        type: array
        minItems: 1
        items:
          type: number
          exclusiveMinimum: 0
      height_max_over_d:
        type: number
        exclusiveMinimum: 0
    required:
    - dpi
    - fig07_cases
    - fig08_cases
    - fig13_shields
    - height_max_over_d
required:
- archive
- physics
- geometry
- hops
- bed_models
- numerics
- mixed_flow
- sweep
- calibration
- analysis
- figures
