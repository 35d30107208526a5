# One rule and one script per figure: a change to a figure script reruns only that figure.
# Every figure is in the Snakemake report (`snakemake --report`) with the caption in workflow/report/.


rule fig04_bed_elevation:
    input:
        DATASETS["bed_elevation"],
    output:
        png=report(f"{RESULTS}/figures/fig04_bed_elevation.png", caption="../report/fig04_bed_elevation.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig04_bed_elevation.pdf",
    params:
        figure=figure_params(),
    log:
        f"{RESULTS}/logs/figures/fig04_bed_elevation.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig04_bed_elevation.py"


rule fig05_normal_deviation:
    input:
        DATASETS["bed_elevation"],
    output:
        png=report(f"{RESULTS}/figures/fig05_normal_deviation.png", caption="../report/fig05_normal_deviation.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig05_normal_deviation.pdf",
    params:
        figure=figure_params(),
    log:
        f"{RESULTS}/logs/figures/fig05_normal_deviation.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig05_normal_deviation.py"


rule fig07_existence_temporarily_regular:
    input:
        DATASETS["existence_density"],
    output:
        png=report(f"{RESULTS}/figures/fig07_existence_temporarily_regular.png", caption="../report/fig07_existence_temporarily_regular.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig07_existence_temporarily_regular.pdf",
    params:
        # the sweep's Shields numbers: the figure says when its calibration runs are at none of them
        figure=figure_params(cases=config["figures"]["fig07_cases"], height_max_over_d=config["figures"]["height_max_over_d"],
                             sweep_shields=list(SWEEP_TAU.values())),
    log:
        f"{RESULTS}/logs/figures/fig07_existence_temporarily_regular.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig07_existence_temporarily_regular.py"


rule fig08_existence_regular_irregular:
    input:
        DATASETS["existence_density"],
    output:
        png=report(f"{RESULTS}/figures/fig08_existence_regular_irregular.png", caption="../report/fig08_existence_regular_irregular.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig08_existence_regular_irregular.pdf",
    params:
        # the sweep's Shields numbers: the figure says when its calibration runs are at none of them
        figure=figure_params(cases=config["figures"]["fig08_cases"], height_max_over_d=config["figures"]["height_max_over_d"],
                             sweep_shields=list(SWEEP_TAU.values())),
    log:
        f"{RESULTS}/logs/figures/fig08_existence_regular_irregular.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig08_existence_regular_irregular.py"


rule fig09_contact_velocities:
    input:
        DATASETS["saltation_statistics"],
    output:
        png=report(f"{RESULTS}/figures/fig09_contact_velocities.png", caption="../report/fig09_contact_velocities.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig09_contact_velocities.pdf",
    params:
        figure=figure_params(),
    log:
        f"{RESULTS}/logs/figures/fig09_contact_velocities.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig09_contact_velocities.py"


rule fig10_saltation_length:
    input:
        DATASETS["saltation_statistics"],
    output:
        png=report(f"{RESULTS}/figures/fig10_saltation_length.png", caption="../report/fig10_saltation_length.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig10_saltation_length.pdf",
    params:
        figure=figure_params(),
    log:
        f"{RESULTS}/logs/figures/fig10_saltation_length.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig10_saltation_length.py"


rule fig11_saltation_height:
    input:
        DATASETS["saltation_statistics"],
    output:
        png=report(f"{RESULTS}/figures/fig11_saltation_height.png", caption="../report/fig11_saltation_height.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig11_saltation_height.pdf",
    params:
        figure=figure_params(),
    log:
        f"{RESULTS}/logs/figures/fig11_saltation_height.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig11_saltation_height.py"


rule fig13_vertical_velocity_pdfs:
    input:
        DATASETS["velocity_pdfs"],
    output:
        png=report(f"{RESULTS}/figures/fig13_vertical_velocity_pdfs.png", caption="../report/fig13_vertical_velocity_pdfs.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig13_vertical_velocity_pdfs.pdf",
    params:
        figure=figure_params(shields=FIG13_SHIELDS),
    log:
        f"{RESULTS}/logs/figures/fig13_vertical_velocity_pdfs.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig13_vertical_velocity_pdfs.py"


rule fig13_vertical_velocity_pdfs_collision_free:
    """Fig. 13's companion: the same PDFs over the saltations that no grain collision relayed."""
    input:
        DATASETS["velocity_pdfs"],
    output:
        png=report(f"{RESULTS}/figures/fig13_vertical_velocity_pdfs_collision_free.png", caption="../report/fig13_vertical_velocity_pdfs_collision_free.rst", category="Figures"),
        pdf=f"{RESULTS}/figures/fig13_vertical_velocity_pdfs_collision_free.pdf",
    params:
        figure=figure_params(shields=FIG13_SHIELDS, selection="collision_free"),
    log:
        f"{RESULTS}/logs/figures/fig13_vertical_velocity_pdfs_collision_free.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/fig13_vertical_velocity_pdfs.py"
