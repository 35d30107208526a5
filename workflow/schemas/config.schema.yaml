# JSON schema (in YAML) of config.yaml; additionalProperties: false everywhere so that a
# misspelled key is named in the error. The engine parameters (physics, geometry, hops, numerics,
# bed_models, the coupling keys of mixed_flow) are defined once, in src/saltation/parameters.py, and
# referred to here through the generated engine_parameters.schema.yaml (`saltation schema`).
$schema: https://json-schema.org/draft/2020-12/schema
description: config.yaml of the saltation study (see docs/study.md)
type: object
additionalProperties: false
properties:
  results_dir:
    type: string
    pattern: ^[A-Za-z0-9._/-]+$
    description: the folder every output of this study goes to (results for the paper's study)
  validation:
    type: object
    additionalProperties: false
    description: the model variant of this study and the studies it is compared with (docs/validation.md)
    properties:
      label:
        type: string
        pattern: ^[A-Za-z0-9._-]+$
        description: this study's name in the validation dataset and figure (paper, extended, ...)
      compare_with:
        type: object
        description: label -> results folder of another study, which must have been run first
        additionalProperties:
          type: string
          pattern: ^[A-Za-z0-9._/-]+$
    required:
    - label
    - compare_with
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
  metadata:
    type: object
    additionalProperties: false
    description: ACDD attributes of every netCDF file (docs/metadata.md; the keys are saltation.output.metadata.PROJECT_FIELDS)
    properties:
      id_prefix:
        type: string
        pattern: ^[A-Za-z0-9._/-]+$
        description: start of each file's ACDD id (no blanks)
      naming_authority:
        type: string
        pattern: ^[A-Za-z0-9._-]+$
        description: reverse-DNS name of whoever issues the ids
      creator_name:
        type: string
        minLength: 1
      creator_email:
        type: string
        minLength: 1
      creator_url:
        type: string
        pattern: ^https?://
      creator_type:
        type: string
        enum: [person, group, institution, position]
      creator_institution:
        type: string
        minLength: 1
      institution:
        type: string
        minLength: 1
      contributor_name:
        type: string
        minLength: 1
      contributor_role:
        type: string
        minLength: 1
      publisher_name:
        type: string
        minLength: 1
      publisher_email:
        type: string
        minLength: 1
      publisher_url:
        type: string
        pattern: ^https?://
      publisher_type:
        type: string
        enum: [person, group, institution, position]
      publisher_institution:
        type: string
        minLength: 1
      project:
        type: string
        minLength: 1
      program:
        type: string
        minLength: 1
      license:
        type: string
        minLength: 1
      acknowledgement:
        type: string
        minLength: 1
      metadata_link:
        type: string
        pattern: ^https?://
    required:
    - id_prefix
    - naming_authority
    - creator_name
    - creator_email
    - creator_url
    - creator_type
    - creator_institution
    - institution
    - contributor_name
    - contributor_role
    - publisher_name
    - publisher_email
    - publisher_url
    - publisher_type
    - publisher_institution
    - project
    - program
    - license
    - acknowledgement
    - metadata_link
  physics:
    $ref: engine_parameters.schema.yaml#/$defs/physics
    description: the physics of the paper's Table 1 (generated from the engine's parameters)
  extensions:
    $ref: engine_parameters.schema.yaml#/$defs/extensions
    description: what the paper lacks, each off by default (generated from the engine's parameters)
  geometry:
    $ref: engine_parameters.schema.yaml#/$defs/geometry
  hops:
    $ref: engine_parameters.schema.yaml#/$defs/hops
  bed_models:
    type: object
    additionalProperties: false
    properties:
      temporarily_set:
        $ref: engine_parameters.schema.yaml#/$defs/bed_model_temporarily_set
      regular:
        $ref: engine_parameters.schema.yaml#/$defs/bed_model_regular
      irregular:
        $ref: engine_parameters.schema.yaml#/$defs/bed_model_irregular
    required:
    - temporarily_set
    - regular
    - irregular
  numerics:
    $ref: engine_parameters.schema.yaml#/$defs/numerics
  mixed_flow:
    type: object
    description: the two-way coupled runs; the engine keys (generated) are passed only to mixed-flow runs
    allOf:
    - $ref: engine_parameters.schema.yaml#/$defs/mixed_flow
    properties:
      seeds:
        type: integer
        minimum: 1
        maximum: 1000
        description: seeds 1..n of the coupled runs per (bed model, Shields number); each is 4-13 whole runs
      numerics:
        $ref: engine_parameters.schema.yaml#/$defs/numerics_overrides
        description: overrides of `numerics` for the coupled runs
    required:
    - seeds
    - numerics
    unevaluatedProperties: false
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
        maximum: 1000
        description: seeds 1..n per point; each a whole run of every bed model
    required:
    - shields
    - seeds
  calibration:
    type: object
    additionalProperties: false
    properties:
      shields:
        description: "the Shields number of Figs. 7-8's calibration runs, or auto (the default): the paper's
          0.23 where the sweep has it, otherwise the sweep's Shields number nearest to it"
        oneOf:
        - type: number
          exclusiveMinimum: 0
        - const: auto
        default: auto
      seeds:
        type: integer
        minimum: 1
        maximum: 1000
        description: seeds 1..n per calibration case; each a whole run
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
            bed_restitution_tangential:
              $ref: engine_parameters.schema.yaml#/$defs/parameters/bed_restitution_tangential
            bed_restitution_normal:
              $ref: engine_parameters.schema.yaml#/$defs/parameters/bed_restitution_normal
          required:
          - bed_model
          - bed_restitution_tangential
          - bed_restitution_normal
    required:
    - shields
    - seeds
    - cases
  sensitivity:
    type: object
    additionalProperties: false
    description: the global sensitivity analysis, `snakemake -j2 sensitivity` (not part of all)
    properties:
      bed_model:
        type: string
        enum: [temporarily_set, regular, irregular]
      shields:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
      seeds: {type: integer, minimum: 1, maximum: 100}
      sample_seed: {type: integer, minimum: 0}
      parameters:
        type: array
        minItems: 2
        uniqueItems: true
        items:
          type: string
          enum: [bed_restitution_tangential, bed_restitution_normal, drag_coefficient_inf, roughness_over_d,
                 added_mass_coefficient, lift_coefficient, turbulence_intensity_u, turbulence_intensity_v,
                 eddy_lifetime_coefficient, von_karman, repose_angle_deg]
      ranges:
        type: object
        additionalProperties:
          type: array
          minItems: 2
          maxItems: 2
          items: {type: number}
      morris:
        type: object
        additionalProperties: false
        properties:
          trajectories: {type: integer, minimum: 2, maximum: 1000}
          levels: {type: integer, minimum: 2, maximum: 20}
        required: [trajectories, levels]
      sobol:
        type: object
        additionalProperties: false
        properties:
          base_samples: {type: integer, minimum: 2, maximum: 65536}
          threshold: {type: number, minimum: 0, maximum: 1}
          max_parameters: {type: integer, minimum: 2, maximum: 20}
        required: [base_samples, threshold, max_parameters]
      run:
        type: object
    required: [bed_model, shields, seeds, sample_seed, parameters, morris, sobol]
  calibration_fits:
    type: object
    additionalProperties: false
    description: fits of (e, f) to targets, `snakemake -j2 calibration_fits` (not part of all)
    properties:
      coefficients:
        type: string
        minLength: 1
        description: the coefficients file the fits write (one fit per bed) and the study's bed_models take (e, f) from
      seeds:
        type: integer
        minimum: 1
        maximum: 100
      grid:
        type: integer
        minimum: 2
        maximum: 20
      fits:
        type: array
        items:
          type: object
          additionalProperties: false
          properties:
            name:
              type: string
              pattern: ^[A-Za-z0-9._-]+$
            bed_model:
              type: string
              enum:
              - temporarily_set
              - regular
              - irregular
            targets:
              description: a target CSV, or a list of them (the fit uses every target of every file)
              oneOf:
              - type: string
              - type: array
                minItems: 1
                items:
                  type: string
            check:
              description: target CSVs the fitted model is checked against out of sample (not fitted)
              oneOf:
              - type: string
              - type: array
                items:
                  type: string
            parameters:
              type: object
          required:
          - name
          - bed_model
          - targets
    required:
    - seeds
    - grid
    - fits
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
            maximum: 10000
            description: irregular beds drawn for Figs. 4-5 (about 20 ms each over 200 d)
          first_seed:
            type: integer
            minimum: 0
          bin_over_d:
            type: number
            exclusiveMinimum: 0
          range_over_d:
            type: number
            exclusiveMinimum: 0
          measure:
            enum: [centre, surface, increment]
            description: what Fig. 4 histograms (docs/model.md §17) - the grain-centre heights, the bed surface (the
              grains' top envelope sampled along the bed) or the increments from one grain to the next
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
          scale_with_grain:
            description: the bins (m/s for reference_grain) scaled by sqrt(R g d / (R g d)_reference)
            type: boolean
            default: false
          reference_grain:
            type: object
            additionalProperties: false
            properties:
              grain_diameter: {type: number, exclusiveMinimum: 0}
              specific_gravity: {type: number, exclusiveMinimum: 1}
              gravity: {type: number, exclusiveMinimum: 0}
            required: [grain_diameter, specific_gravity, gravity]
          mode_smoothing_bins:
            type: number
            minimum: 0
        required:
        - min
        - max
        - bin_width
        - mode_smoothing_bins
        dependentRequired:
          scale_with_grain: [reference_grain]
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
  readings:
    type: object
    additionalProperties: false
    description: the readings of the paper the claims report judges by, and the readings matrix (docs/model.md §17)
    properties:
      temporarily_set_datum:
        enum: [collision_plane, virtual_grain_mean]
        description: the datum of the temporarily-set heights (claim 2)
      hop:
        enum: [bed_contact, collision_free]
        description: every flight from bed contact to bed contact, or only those no grain collision relayed (claims 4-7)
      fig10_11:
        enum: [corrected, clear_water]
        description: Figs. 10-11 as the paper plots them (times the mixed-flow ratio of Fig. 12) or in clear water
      matrix:
        type: object
        additionalProperties: false
        description: '`snakemake -j2 readings`: every claim under each reading one switch away'
        properties:
          bed_height_readings:
            type: array
            minItems: 1
            uniqueItems: true
            items:
              enum: [absolute_redrawn, uniform_increment, normal_increment_redrawn, normal_increment_clamped]
          measures:
            type: array
            minItems: 1
            uniqueItems: true
            items:
              enum: [centre, surface, increment]
          bed_elevation_beds:
            type: integer
            minimum: 1
            maximum: 10000
            description: irregular beds per reading (about 20-300 ms each over 200 d)
          sweep:
            type: object
            additionalProperties: false
            description: the reduced sweep of the irregular bed under each other reading of eq. (1)
            properties:
              shields:
                type: array
                minItems: 1
                uniqueItems: true
                items:
                  type: number
                  exclusiveMinimum: 0
                description: a subset of sweep.shields (the other beds' runs are the study's own)
              seeds:
                type: integer
                minimum: 1
                description: seeds 1..n of the study's
            required:
            - shields
            - seeds
          calibration_seeds:
            type: integer
            minimum: 1
            description: seeds 1..n of the study's calibration, for claim 3 under each reading of eq. (1)
          fig12_closures:
            type: array
            uniqueItems: true
            items:
              enum: [fixed_mpm, owen_bagnold, pickup_deposition]
            description: grain-count closures whose Fig. 12 (claims 5-6) the matrix shows beside the configured one
          fig12_seeds:
            type: integer
            minimum: 1
            description: coupled runs per (bed, Shields number of readings.matrix.sweep), seeds 1..n of the study's
        required:
        - bed_height_readings
        - measures
        - bed_elevation_beds
        - sweep
        - calibration_seeds
        - fig12_closures
        - fig12_seeds
    required:
    - temporarily_set_datum
    - hop
    - fig10_11
    - matrix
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
        description: "Fig. 13's Shields numbers, or auto (the default): the paper's 0.1, 0.23, 0.5 where the
          sweep has them all, otherwise the sweep's lowest, middle and highest"
        oneOf:
        - type: array
          minItems: 1
          items:
            type: number
            exclusiveMinimum: 0
        - const: auto
        default: auto
      height_max_over_d:
        type: number
        exclusiveMinimum: 0
    required:
    - dpi
    - fig07_cases
    - fig08_cases
    - height_max_over_d
required:
- results_dir
- validation
- archive
- metadata
- physics
- extensions
- geometry
- hops
- bed_models
- numerics
- mixed_flow
- sweep
- calibration
- analysis
- readings
- figures
